#pragma once
// The robot model: an immutable kinematic tree with inertias and collision shapes, loaded from URDF
// (urdfdom). Pinocchio's split: RobotModel is shared, read-only, by every thread; each thread owns
// a RobotData (kinematics.hpp) with the poses it computes.
//
// Frames and units: every link L has a frame; X_PL is L's pose in its parent P. Positions in
// metres, angles in radians, masses in kilograms, inertias in kg m^2 about the link's CoM, in the
// link frame. Joint values q are the independent joints in model order (mimic joints follow their
// master: q_mimic = multiplier * q_master + offset).
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace urdf {
class Joint;
class JointMimic;
}  // namespace urdf

namespace afford::robot {

/// A URDF or description file that cannot be used; the message names the file and the element.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType { fixed, revolute, continuous, prismatic };

/// A collision primitive in its link's frame. Meshes are approximated by their bounding box when
/// the URDF gives a scale-free mesh we cannot read (no mesh files are needed).
struct CollisionShape {
  enum class Kind { box, sphere, cylinder, capsule } kind = Kind::box;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< shape frame S in link frame L
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< box: full extents; sphere: (r,-,-);
                                                   ///< cylinder/capsule: (r, length, -) along z
};

struct Link {
  std::string name;
  int parent = -1;         ///< index of the parent link, -1 for the root
  std::string joint_name;  ///< the joint from the parent ("" for the root)
  JointType joint_type = JointType::fixed;
  Eigen::Isometry3d X_PJ =
      Eigen::Isometry3d::Identity();  ///< joint frame in the parent link frame (URDF origin)
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();  ///< unit axis in the joint frame
  int q_index = -1;  ///< index in q of the joint (or of its master for a mimic), -1 if fixed
  double mimic_multiplier = 1, mimic_offset = 0;
  bool is_mimic = false;
  double mass = 0;                                      ///< kg
  Eigen::Vector3d com_L = Eigen::Vector3d::Zero();      ///< CoM in the link frame, m
  Eigen::Matrix3d inertia_L = Eigen::Matrix3d::Zero();  ///< about the CoM, in the link frame
  std::vector<CollisionShape> collision;

  // Derived at load, for the kinematics' inner loop.
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();  ///< X_PJ's rotation
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();      ///< X_PJ's translation
  bool R_PJ_is_identity = true;
  int axis_k = -1;         ///< 0, 1, 2 when axis_J is +-x, +-y, +-z; -1 otherwise
  double axis_sign = 1.0;  ///< the sign of that axis
};

/// The hot part of a link for the kinematics' inner loops, packed (a Link is mostly cold data).
struct KinematicStep {
  Eigen::Matrix3d R_PJ;
  Eigen::Vector3d p_PJ;
  Eigen::Vector3d axis_J;
  Eigen::Vector3d com_L;
  double mass;
  double axis_sign;
  double mimic_multiplier;
  double mimic_offset;
  int parent;
  int q_index;
  JointType joint_type;
  int axis_k;
  bool R_PJ_is_identity;
  bool is_mimic;
  /// A fixed frame with no moving joint below it (a TCP, a sole, a sensor): not computed by the
  /// tree walk; its pose is anchor's times X_AL, its mass is merged into the anchor's.
  bool lazy;
  int anchor;
  Eigen::Isometry3d X_AL;
  bool revolute() const {
    return joint_type == JointType::revolute || joint_type == JointType::continuous;
  }
  double value(const Eigen::VectorXd& q) const {
    return q_index < 0 ? 0.0 : is_mimic ? mimic_multiplier * q[q_index] + mimic_offset : q[q_index];
  }
};

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();  ///< rad/s or m/s
  double effort = std::numeric_limits<double>::infinity();
};

class RobotModel {
 public:
  /// Loads a URDF file. Throws ModelError naming the file and element at fault.
  static RobotModel from_urdf_file(const std::string& path);
  static RobotModel from_urdf_string(const std::string& xml, const std::string& source_name);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  /// Links in topological order: a parent comes before its children.
  const std::vector<Link>& links() const { return links_; }
  /// The same links' kinematic data, packed for speed.
  const std::vector<KinematicStep>& steps() const { return steps_; }
  int num_links() const { return static_cast<int>(links_.size()); }
  /// Number of independent joints (the size of q).
  int dof() const { return static_cast<int>(joint_names_.size()); }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<JointLimits>& limits() const { return limits_; }
  double total_mass() const { return total_mass_; }
  /// Index of the link (frame) of that name; throws ModelError naming the model if unknown.
  int link_index(const std::string& name) const;
  std::optional<int> find_link(const std::string& name) const;
  /// Index in q of a joint; throws ModelError if unknown or not independent.
  int joint_index(const std::string& name) const;
  /// Joint values at the middle of the limits (0 for unlimited joints).
  Eigen::VectorXd neutral() const;
  /// For each link, whether link a is an ancestor of (or equal to) link b.
  bool is_ancestor(int a, int b) const;
  /// SHA-256-free content hash of the URDF text (FNV-1a 64 bit), for files made for this model.
  uint64_t urdf_hash() const { return urdf_hash_; }

 private:
  // Stages of from_urdf_string: a link's joint into l (an independent one also into the joint
  // tables; a mimic one returns what it mimics), then the tree walk's steps.
  std::shared_ptr<urdf::JointMimic> add_joint(const urdf::Joint& j, Link& l,
                                              const std::string& source);
  void build_steps();

  std::string name_, source_;
  std::vector<Link> links_;
  std::vector<KinematicStep> steps_;
  std::vector<std::string> joint_names_;
  std::vector<JointLimits> limits_;
  std::map<std::string, int> link_index_, joint_index_;
  std::vector<int> subtree_size_;  // links in pre-order: a's subtree is [a, a + size)
  double total_mass_ = 0;
  uint64_t urdf_hash_ = 0;
};

/// Joint values beyond this (rad or m: 159 turns, a kilometre) are no joint positions.
inline constexpr double kMaxJointValue = 1000.0;

/// Sets joints of q from "name=value" texts (rad or m), e.g. "neck_pitch=0.6". Throws ModelError
/// naming the text for a missing '=', an unknown joint or a value that is no finite number of at
/// most kMaxJointValue. Returns
/// the texts whose value lies outside its joint's limits (q is set anyway): the caller warns or
/// refuses.
std::vector<std::string> set_joint_values(const RobotModel& model, Eigen::VectorXd& q,
                                          const std::vector<std::string>& assignments);

}  // namespace afford::robot
