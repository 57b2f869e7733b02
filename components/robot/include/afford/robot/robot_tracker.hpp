#pragma once
// Where the robot and the frames fixed on it (its head camera) were at a given time (issue 18,
// point 1): the robot's states in a StateBuffer, and forward kinematics from the state at that
// time. A sensor sample stamped t is placed with the robot's pose at t, as tf2's
// lookupTransform(t) does. Thread-safe: states come on one thread, look-ups on others. No DDS.
//
// Frames: W world, S stance (feet on the ground, as afford-sim-robot stands: robot/stance.hpp),
// F a URDF link (e.g. head_camera, whose axes are optical: z forward, x right, y down).
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/state_buffer.hpp>

namespace afford::robot {

struct FramePoseAt {
  int64_t t_ns = 0;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  ///< stance in the world at t
  Eigen::Isometry3d X_SF = Eigen::Isometry3d::Identity();  ///< the frame in the stance frame at t
  Eigen::Isometry3d X_WF() const { return X_WS * X_SF; }
};

class RobotTracker {
 public:
  explicit RobotTracker(std::shared_ptr<const Robot> robot, StateBufferOptions options = {});

  /// Adds a state (q in the model's order); throws std::invalid_argument for a q of another size
  /// than the model's, or as StateBuffer::add.
  void add(TimedState s);
  /// The link `frame`'s pose at t, from the state interpolated at t; nullopt (and *why) when t is
  /// not covered (StateBuffer::at) or the robot has no such link.
  std::optional<FramePoseAt> at(int64_t t_ns, const std::string& frame,
                                std::string* why = nullptr) const;
  /// Whether `frame` is a link of the robot (a sensor on it), not a frame elsewhere.
  bool has_frame(const std::string& frame) const {
    return robot_->model.find_link(frame).has_value();
  }
  /// The newest state's stamp (0: none yet).
  int64_t newest_ns() const;

  const Robot& robot() const { return *robot_; }

 private:
  std::shared_ptr<const Robot> robot_;
  Root root_;  // S as the world: the stance root at the identity
  mutable std::mutex mutex_;
  StateBuffer buffer_;
  mutable RobotData data_;  // scratch of the look-ups, under mutex_
};

}  // namespace afford::robot
