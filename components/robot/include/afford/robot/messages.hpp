#pragma once
// RobotState messages (idl/afford/msg/robot.idl) as the robot library's types.
#include <string>

#include <afford/msg/robot.h>
#include <afford/robot/model.hpp>
#include <afford/robot/robot_tracker.hpp>
#include <afford/robot/state_buffer.hpp>

namespace afford::robot {

/// The message's stamp, X_WS and positions, q in the model's order (a message may name its joints
/// in any order). Throws std::invalid_argument naming what is wrong: a joint of the model missing,
/// names and positions of different sizes.
TimedState timed_state_from_msg(const msg::RobotState& m, const RobotModel& model);

/// Adds a RobotState message to the tracker; false (and *why) when it is refused, the tracker
/// unchanged.
bool add_state_msg(RobotTracker& tracker, const msg::RobotState& m, std::string* why);

}  // namespace afford::robot
