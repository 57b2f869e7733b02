#pragma once
// The scene of a hypotheses message (issue 17): the Primitives of the last frames, kept to find the
// frame an AffordanceHypotheses message was made from (they share the header), and its primitives
// as the IK's obstacles in the stance frame. For the processes that send the scene to the IK
// (afford-planner, afford-verify). Not thread-safe: the caller holds its own lock.
#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include <afford/msg/affordances.h>
#include <afford/msg/perception.h>
#include <afford/ik/scene.hpp>
#include <afford/msg/time.hpp>

namespace afford::ik {

using msg::same_frame;

class SceneFrames {
 public:
  /// Frames kept: a hypotheses message comes ~0.1 s after its frame's primitives, while camera
  /// frames come at 30 Hz at most; 16 frames are half a second of them.
  static constexpr std::size_t kDefaultFramesKept = 16;
  explicit SceneFrames(std::size_t kept = kDefaultFramesKept) : kept_(kept) {}

  void add(const msg::Primitives& m);
  /// Whether the primitives of this frame (a hypotheses message's header) are kept.
  bool has(const msg::Header& frame) const;
  /// The hypotheses' frame's primitives as obstacles in the stance frame (seen from the message's
  /// X_SC); nullopt when that frame is not kept. Throws perception::InputError (a
  /// std::runtime_error) for malformed primitives, naming what is wrong.
  std::optional<std::vector<Obstacle>> obstacles_of(const msg::AffordanceHypotheses& m) const;

 private:
  std::size_t kept_;
  std::deque<msg::Primitives> frames_;
};

}  // namespace afford::ik
