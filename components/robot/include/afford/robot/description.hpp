#pragma once
// What planning needs beyond the URDF, from a YAML robot description beside it:
//
//   robot: armar4_like                # must equal the URDF's <robot name>
//   urdf: armar4_like.urdf            # relative to this file
//   end_effectors:
//     left_foot:
//       kind: foot                    # hand | foot
//       link: l_ankle_roll_link       # URDF link the TCP is fixed to
//       tcp: {xyz: [0, 0, -0.08], rpy: [0, 0, 0]}   # X_LE: the TCP frame E in the link frame
//       contacts: [[0.13, 0.05, 0], [0.13, -0.05, 0], [-0.09, 0.05, 0], [-0.09, -0.05, 0]]  # in E
//   rest_posture: {l_knee: 0.3, ...}  # radians; unnamed joints: 0 clamped to the limits
//   groups: {left_leg: [l_hip_yaw, ...]}
//   self_collision:
//     allowed_pairs: [[torso, l_upper_arm]]   # never checked (besides adjacent links)
//
// TCP convention (Fig. 7 of the paper): z_eef points out of the contact surface into the end
// effector (so "z_eef aligned with n" puts a palm or a sole flat on a surface of normal n), y_eef
// is the axis a closed hand wraps around (aligned with a handrail for grasp/hold), and
// x_eef = y_eef x z_eef (along the fingers, or the toes).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/robot/model.hpp>

namespace afford::robot {

struct EndEffector {
  std::string name;
  enum class Kind { hand, foot } kind = Kind::hand;
  int link = -1;                                           ///< link index in the model
  Eigen::Isometry3d X_LE = Eigen::Isometry3d::Identity();  ///< TCP in the link frame
  std::vector<Eigen::Vector3d>
      contacts_E;  ///< contact points, in E: sole corners (feet), palm corners
};

struct RobotDescription {
  std::string source;  ///< the YAML file
  std::string robot_name;
  std::string urdf_path;  ///< absolute or relative to the working directory
  std::vector<EndEffector> end_effectors;
  Eigen::VectorXd rest_posture;                              ///< size model.dof()
  std::map<std::string, std::vector<int>> groups;            ///< joint indices
  std::vector<std::pair<int, int>> allowed_collision_pairs;  ///< link indices

  /// Reads a description (names are resolved later by bind()). Throws ModelError naming the file,
  /// line and element at fault.
  static RobotDescription load(const std::string& path);
  /// Resolves names against the model; throws ModelError on a mismatch (unknown link, joint,
  /// robot name, rest posture outside the limits).
  void bind(const RobotModel& model);

  const EndEffector& end_effector(const std::string& name) const;  ///< throws ModelError

  // Names as read, resolved by bind().
  struct Raw;
  std::shared_ptr<const Raw> raw;
};

/// Loads the description and its URDF, binds them: the usual way to get a usable robot.
struct Robot {
  RobotModel model;
  RobotDescription description;
  static Robot load(const std::string& description_path);
  /// A URDF with a description file given separately (its `urdf:` key is then ignored).
  static Robot load(const std::string& urdf_path, const std::string& description_path);
};

/// The description of the bundled humanoid (models/armar4_like), every component's default robot,
/// in the data folder (afford::data_file).
std::string bundled_robot_path();

}  // namespace afford::robot
