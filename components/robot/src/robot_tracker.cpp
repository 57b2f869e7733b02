#include <afford/robot/robot_tracker.hpp>

#include <fmt/format.h>

#include <afford/robot/stance.hpp>

namespace afford::robot {

RobotTracker::RobotTracker(std::shared_ptr<const Robot> robot, StateBufferOptions options)
    : robot_(std::move(robot)),
      root_(stance_root(*robot_)),
      buffer_(options),
      data_(robot_->model) {}

void RobotTracker::add(TimedState s) {
  if (s.q.size() != robot_->model.dof())
    throw std::invalid_argument(fmt::format("a robot state of {} joints for a model of {}",
                                            s.q.size(), robot_->model.dof()));
  std::lock_guard lock(mutex_);
  buffer_.add(std::move(s));
}

std::optional<FramePoseAt> RobotTracker::at(int64_t t_ns, const std::string& frame,
                                            std::string* why) const {
  const auto link = robot_->model.find_link(frame);
  if (!link) {
    if (why) *why = fmt::format("'{}' is no link of {}", frame, robot_->model.name());
    return std::nullopt;
  }
  std::lock_guard lock(mutex_);
  const auto s = buffer_.at(t_ns, why);
  if (!s) return std::nullopt;
  forward_kinematics(robot_->model, data_, s->q, root_);
  return FramePoseAt{t_ns, s->X_WS, frame_pose(robot_->model, data_, *link)};
}

int64_t RobotTracker::newest_ns() const {
  std::lock_guard lock(mutex_);
  return buffer_.newest_ns();
}

}  // namespace afford::robot
