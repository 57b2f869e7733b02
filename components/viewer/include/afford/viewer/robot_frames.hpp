#pragma once
// The robot's links as Foxglove's URDF layer needs them: every link's pose in its parent link (the
// URDF's own tree) from afford/robot/state's joints, and world -> the URDF root placed so that the
// robot stands where the state says (by its anchor end effector, the left sole: the root of the
// simulator and the IK), as one foxglove::FrameTransforms. Joints the state does not name keep
// the rest posture.
#include <mutex>
#include <string>

#include <afford/msg/robot.h>
#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>

namespace afford::viewer {

class RobotFrames {
 public:
  /// Throws ModelError when the robot has no end effector to stand on.
  explicit RobotFrames(robot::Robot robot);
  /// world -> stance, world -> the URDF root, and parent -> child for every link (CDR). Without
  /// the anchor's pose in the state: world -> stance only. Thread-safe.
  std::string transforms_cdr(const msg::RobotState& state);

 private:
  robot::Robot robot_;
  std::string anchor_;  // end effector the robot stands on
  std::mutex mutex_;    // data_ is scratch
  robot::RobotData data_;
};

}  // namespace afford::viewer
