#pragma once
// Leg loop closure: with one foot fixed to the world, place the other foot's TCP at a required pose
// by the joints of its leg (double-support sampling and planning, Sec. 2 and 4 of the paper).
//
// The leg is the path of moving joints from the foot up to the first link that also carries the
// other foot (the pelvis). A leg of the bundled robot's structure (hip yaw-roll-pitch about one
// point, knee pitch, ankle pitch-roll about one point, straight along -z at q = 0) is solved in
// closed form (Kajita et al.'s analytic leg IK), falling back to damped least squares when that
// branch misses; any other leg by damped least squares alone.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>

namespace afford::robot {

class LegIK {
 public:
  /// foot: the end effector to place; other_foot: the one standing (whose leg is not moved).
  LegIK(const RobotModel& model, const RobotDescription& description, const std::string& foot,
        const std::string& other_foot);

  bool closed_form() const { return closed_form_; }
  /// q indices of the leg's joints, from the hip to the ankle.
  const std::vector<int>& joints() const { return joints_; }

  /// Sets the leg's joints in q (the others untouched) so that the foot's TCP reaches X_WE in the
  /// world of `root` (which must not be on this leg). Returns false, with q unchanged, when no
  /// solution within the joint limits reaches it to 1e-6 m and 1e-5 rad. `data` is scratch.
  /// allow_numeric = false keeps to the closed form (fast; for sampling, where a miss only drops
  /// a sample); legs without a closed form then always fail.
  bool solve(const RobotModel& model, RobotData& data, Eigen::VectorXd& q, const Root& root,
             const Eigen::Isometry3d& X_WE, bool allow_numeric = true) const;

 private:
  /// The closed form needs 6 revolute joints, axes z x y y y x, unrotated joint frames, the hip
  /// axes through one point, thigh and shank along -z, the ankle axes through one point: sets
  /// closed_form_ and its lengths when the leg has that structure.
  void detect_closed_form(const RobotModel& model);
  enum class ClosedForm { solved, out_of_reach, other };
  ClosedForm solve_closed_form(const RobotModel& model, RobotData& data, Eigen::VectorXd& q,
                               const Root& root, const Eigen::Isometry3d& X_WE,
                               Eigen::VectorXd& seed) const;
  bool solve_numeric(const RobotModel& model, RobotData& data, Eigen::VectorXd& q, const Root& root,
                     const Eigen::Isometry3d& X_WE, const Eigen::VectorXd& start,
                     int iterations) const;

  int foot_link_ = -1;
  int base_link_ = -1;  ///< the pelvis: where the leg hangs from
  Eigen::Isometry3d X_LE_ = Eigen::Isometry3d::Identity();
  std::vector<int> joints_;
  std::vector<int> joint_links_;
  bool closed_form_ = false;
  // Closed-form geometry, in the base link's frame at q = 0.
  Eigen::Vector3d p_base_hip_ = Eigen::Vector3d::Zero();  ///< hip centre (the three hip axes meet)
  double thigh_ = 0, shank_ = 0;                          ///< hip-knee and knee-ankle lengths
  Eigen::Isometry3d X_ankle_E_ =
      Eigen::Isometry3d::Identity();  ///< TCP in the ankle-roll link frame
};

}  // namespace afford::robot
