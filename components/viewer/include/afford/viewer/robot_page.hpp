#pragma once
// What the viewer's page needs to draw the robot (served as /robot.json): the URDF text, and for
// each end effector its link and TCP offset X_LE, so that the page can place the URDF where
// afford/robot/state says the end effectors are (the URDF's root floats).
#include <string>

#include <afford/robot/description.hpp>

namespace afford::viewer {

/// {"name", "urdf", "anchor": the end effector the robot stands on (left_foot, else the first
/// foot, else the first), "end_effectors": {NAME: {"link", "X_LE": {position, orientation}}}}.
std::string robot_page_json(const robot::Robot& robot, const std::string& urdf_text);

/// The end effector the robot stands on, by which the page and Foxglove's frames place it: the
/// left sole is the root of the simulated robot and of the IK (docs/statecharts.md, docs/ik.md);
/// else the first foot, else the first end effector; "" when it has none.
std::string anchor_end_effector(const robot::RobotDescription& d);

}  // namespace afford::viewer
