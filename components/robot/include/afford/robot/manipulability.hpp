#pragma once
// Manipulability of an end effector: Yoshikawa's measure and the extended one of Vahrenkamp et al.
// (2012, "Manipulability analysis", ref. 19 of the paper): joint limits penalised only for the
// motion toward them, the worst case over the task space's hyperoctants, rotation scaled against
// translation, and a penalty for the limb's distance to the rest of the body.
#include <limits>
#include <vector>

#include <Eigen/Core>

#include <afford/robot/model.hpp>

namespace afford::robot {

/// sqrt(det(J J^T)) (Yoshikawa 1985). J: task rows x joints.
double yoshikawa(const Eigen::MatrixXd& J);

/// Directional joint-limit penalties in [0, 1] (ref. 19, from the gradient of Tsai's limit function
/// H = sum_j range_j^2 / (4 (q_j - lower_j) (upper_j - q_j))): p_j = 1 / sqrt(1 + |dH/dq_j|) for
/// the motion toward the nearer limit, 1 for the motion away from it (and for unlimited joints);
/// 0 toward a limit the joint is at.
struct LimitPenalties {
  Eigen::VectorXd up;    ///< joint j moving toward its upper limit
  Eigen::VectorXd down;  ///< toward its lower limit
};
LimitPenalties joint_limit_penalties(const std::vector<JointLimits>& limits,
                                     const Eigen::VectorXd& q, const std::vector<int>& joints);

/// Rotational rows of a twist Jacobian are scaled by this length (m/rad) against the translational
/// ones: a rotation about the TCP of 1 rad/s moves a point at the hand's edge (the bundled robot's
/// palm is 0.18 m long: 0.09 m from the TCP) by about 0.1 m/s, so both parts count alike for a
/// hand-sized end effector.
constexpr double kRotationScaleM = 0.1;
/// k of the self-distance penalty 1 - exp(-k d) (1/m): 0.95 at 0.1 m (a hand's width from the
/// body), 0.78 at 5 cm, 0.26 at 1 cm.
constexpr double kSelfDistanceGainPerM = 30.0;

struct ManipulabilityParams {
  double rotation_scale_m = kRotationScaleM;
  double self_distance_gain_per_m = kSelfDistanceGainPerM;
};

/// The extended manipulability of ref. 19, in [0, 1]. J: task rows x joints (a 6-row twist
/// Jacobian [v; w] has its rows 3..5 scaled by rotation_scale_m first); penalties: of J's columns.
/// For each hyperoctant of the task space (a sign s_i per row), entry (i, j) of J is scaled by
/// joint j's penalty toward the limit that a task motion of sign s_i drives it to (up where
/// s_i J_ij > 0); the measure is the isotropy (smallest over largest singular value) of the worst
/// hyperoctant, times the self-distance penalty 1 - exp(-k d). 0 at a singularity or a limit.
double extended_manipulability(const Eigen::MatrixXd& J, const LimitPenalties& penalties,
                               double self_distance_m = std::numeric_limits<double>::infinity(),
                               const ManipulabilityParams& params = {});

}  // namespace afford::robot
