#pragma once
// Whole-body kinematics on a RobotModel: forward kinematics of every frame, geometric Jacobians,
// centre of mass and the COG Jacobian of Eq. 8 of the paper, with any link fixed to the world.
//
//   RobotData data(model);                        // one per thread
//   Root root{model.link_index("l_sole"), X_W_lsole};
//   forward_kinematics(model, data, q, root);
//   Eigen::Isometry3d X_WH = frame_pose(model, data, hand);
//   Eigen::Vector3d p_WCom = center_of_mass(model, data);
//
// Jacobians are geometric: rows (vx, vy, vz, wx, wy, wz) of the frame origin's velocity and the
// frame's angular velocity, both expressed in the world frame, one column per independent joint
// (mimic joints add to their master's column).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/robot/model.hpp>

namespace afford::robot {

/// Which frame is fixed to the world, and where (e.g. the left sole on the ground).
struct Root {
  int link = 0;                                            ///< 0: the URDF root
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  ///< pose of that frame in the world
};

using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Jacobian3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// Per-thread scratch of the kinematics (Pinocchio's Data). Poses are kept relative to the URDF
/// root B, plus X_WB, so that changing the root costs one transform, not a second pass.
struct RobotData {
  explicit RobotData(const RobotModel& model);
  std::vector<Eigen::Matrix3d> R_BL;  ///< link orientations in the URDF root frame B
  std::vector<Eigen::Vector3d> p_BL;  ///< link origins in B
  std::vector<Eigen::Vector3d> a_B;   ///< joint axes in B (moving joints)
  std::vector<double> sin_q, cos_q;   ///< per link, of its revolute joint's angle
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Root root;
  // Centre-of-mass scratch: per link, mass and mass-weighted CoM position of its subtree, in B.
  std::vector<double> subtree_mass;
  std::vector<Eigen::Vector3d> subtree_mc_B;
  Eigen::Vector3d mc_B = Eigen::Vector3d::Zero();  ///< sum over links of m * p_BCom
};

/// Computes every link pose for joint values q (size model.dof()). Throws std::invalid_argument on
/// a wrong size or a non-finite value.
void forward_kinematics(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q,
                        const Root& root = {});

/// X_WL of a link (frame), after forward_kinematics.
Eigen::Isometry3d frame_pose(const RobotModel& model, const RobotData& data, int link);
/// X_BL: the same in the URDF root frame B.
Eigen::Isometry3d pose_in_root_frame(const RobotModel& model, const RobotData& data, int link);

/// Whole-body centre of mass in the world, after forward_kinematics.
Eigen::Vector3d center_of_mass(const RobotModel& model, RobotData& data);

/// Geometric Jacobian of a frame's origin (optionally of a point p_LP_L fixed in the frame),
/// relative to the root frame of the last forward_kinematics, in the world frame.
void frame_jacobian(const RobotModel& model, const RobotData& data, int link, Jacobian6& J,
                    const Eigen::Vector3d& p_LP_L = Eigen::Vector3d::Zero());

/// COG Jacobian (Eq. 8): d p_WCom / d q with the root frame fixed, 3 x dof.
void com_jacobian(const RobotModel& model, RobotData& data, Jacobian3& J);

namespace detail {
/// sin and cos of x together, as exact as std::sin/std::cos for |x| < 1e6 and about 3x faster.
void fast_sincos(double x, double& s, double& c);
}  // namespace detail

/// Value of every joint, mimic joints included, indexed like links (0 for fixed joints).
double joint_value(const Link& link, const Eigen::VectorXd& q);

}  // namespace afford::robot
