#pragma once
// The double-support stance that reachability maps and IK share: the stance frame S lies between
// the soles on the ground (x forward, z up); the left sole's TCP at (0, w/2, 0), the right one's at
// (0, -w/2, 0), both level and facing +x.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>

namespace afford::robot {

struct Stance {
  double width_m = 0;                                          ///< between the soles' centres
  Eigen::Isometry3d X_S_left = Eigen::Isometry3d::Identity();  ///< left sole TCP in S
  Eigen::Isometry3d X_S_right = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> left_contacts_S, right_contacts_S;  ///< sole contact points in S
};

/// width_m <= 0: the soles as far apart as at the rest posture. Throws ModelError for unknown feet.
Stance double_support_stance(const Robot& robot, double width_m = 0,
                             const std::string& left_foot = "left_foot",
                             const std::string& right_foot = "right_foot");

/// The kinematic root that stands the robot at its double-support stance with S at X_WS: the left
/// sole fixed where the stance puts it (afford-sim-robot's and the sensor frames' convention).
Root stance_root(const Robot& robot, const Eigen::Isometry3d& X_WS = Eigen::Isometry3d::Identity());

}  // namespace afford::robot
