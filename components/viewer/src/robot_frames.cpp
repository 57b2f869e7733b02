#include <afford/viewer/robot_frames.hpp>

#include <fmt/format.h>

#include <afford/msg/eigen_conversions.hpp>
#include <afford/viewer/foxglove_cdr.hpp>
#include <afford/viewer/robot_page.hpp>

namespace afford::viewer {
namespace {

std::string anchor_of(const robot::RobotDescription& d) {
  auto a = anchor_end_effector(d);
  if (a.empty()) throw robot::ModelError(fmt::format("{}: no end effector to stand on", d.source));
  return a;
}

}  // namespace

RobotFrames::RobotFrames(robot::Robot robot)
    : robot_(std::move(robot)), anchor_(anchor_of(robot_.description)), data_(robot_.model) {}

std::string RobotFrames::transforms_cdr(const msg::RobotState& state) {
  std::vector<FrameTransform> tfs{{"world", "stance", state.X_WS()}};
  const msg::EndEffectorPose* anchor = nullptr;
  for (const auto& e : state.end_effectors())
    if (e.name() == anchor_) anchor = &e;
  if (!anchor) return frame_transforms_cdr(state.header().stamp(), tfs);
  const auto& model = robot_.model;
  Eigen::VectorXd q = robot_.description.rest_posture;
  for (std::size_t i = 0; i < state.joint_names().size() && i < state.positions().size(); ++i) {
    try {
      q[model.joint_index(state.joint_names()[i])] = state.positions()[i];
    } catch (const robot::ModelError&) {  // a joint of another model: not ours to draw
    }
  }
  const auto& ee = robot_.description.end_effector(anchor_);
  const robot::Root root{ee.link, msg::from_msg(anchor->X_WE()) * ee.X_LE.inverse()};
  std::lock_guard lock(mutex_);
  robot::forward_kinematics(model, data_, q, root);
  const auto& links = model.links();
  tfs.push_back({"world", links.front().name, msg::to_msg(robot::frame_pose(model, data_, 0))});
  for (std::size_t l = 1; l < links.size(); ++l) {
    const int parent = links[l].parent;
    const Eigen::Isometry3d X_PL = robot::pose_in_root_frame(model, data_, parent).inverse() *
                                   robot::pose_in_root_frame(model, data_, static_cast<int>(l));
    tfs.push_back({links[static_cast<std::size_t>(parent)].name, links[l].name, msg::to_msg(X_PL)});
  }
  return frame_transforms_cdr(state.header().stamp(), tfs);
}

}  // namespace afford::viewer
