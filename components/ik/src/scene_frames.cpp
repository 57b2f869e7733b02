#include <afford/ik/scene_frames.hpp>

#include <algorithm>

#include <afford/msg/eigen_conversions.hpp>
#include <afford/perception/messages.hpp>

namespace afford::ik {

void SceneFrames::add(const msg::Primitives& m) {
  frames_.push_back(m);
  while (frames_.size() > kept_) frames_.pop_front();
}

bool SceneFrames::has(const msg::Header& frame) const {
  return std::any_of(frames_.begin(), frames_.end(),
                     [&](const auto& p) { return same_frame(p.header(), frame); });
}

std::optional<std::vector<Obstacle>> SceneFrames::obstacles_of(
    const msg::AffordanceHypotheses& m) const {
  for (const auto& p : frames_) {
    if (same_frame(p.header(), m.header()))
      return ik::obstacles_of(perception::from_msg(p), msg::from_msg(m.X_SC()));
  }
  return std::nullopt;
}

}  // namespace afford::ik
