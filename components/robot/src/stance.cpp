#include <afford/robot/stance.hpp>

#include <cmath>

#include <afford/robot/kinematics.hpp>

namespace afford::robot {

Stance double_support_stance(const Robot& robot, double width_m, const std::string& left_foot,
                             const std::string& right_foot) {
  const auto& m = robot.model;
  const auto& lf = robot.description.end_effector(left_foot);
  const auto& rf = robot.description.end_effector(right_foot);
  Stance s;
  s.width_m = width_m;
  if (s.width_m <= 0) {  // as at the rest posture, with the left sole as the root
    RobotData data(m);
    forward_kinematics(m, data, robot.description.rest_posture, Root{lf.link, lf.X_LE.inverse()});
    s.width_m = std::abs((frame_pose(m, data, rf.link) * rf.X_LE).translation().y());
  }
  s.X_S_left.translation() = Eigen::Vector3d(0, s.width_m / 2, 0);
  s.X_S_right.translation() = Eigen::Vector3d(0, -s.width_m / 2, 0);
  for (const auto& c : lf.contacts_E) s.left_contacts_S.push_back(s.X_S_left * c);
  for (const auto& c : rf.contacts_E) s.right_contacts_S.push_back(s.X_S_right * c);
  return s;
}

Root stance_root(const Robot& robot, const Eigen::Isometry3d& X_WS) {
  const auto stance = double_support_stance(robot);
  const auto& lf = robot.description.end_effector("left_foot");
  return Root{lf.link, X_WS * stance.X_S_left * lf.X_LE.inverse()};
}

}  // namespace afford::robot
