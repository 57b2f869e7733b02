#pragma once
// Manipulability of an end effector: Yoshikawa's measure and the extended one of Vahrenkamp et al.
// (2012, ref. 19 of the paper), which penalises joints near their limits.
#include <vector>

#include <Eigen/Core>

#include <afford/robot/model.hpp>

namespace afford::robot {

/// sqrt(det(J J^T)) (Yoshikawa 1985). J: task rows x joints.
double yoshikawa(const Eigen::MatrixXd& J);

/// Joint-limit penalty weights in (0, 1] (Chan and Dubey's gradient of Tsai's limit function, as
/// used by Vahrenkamp et al.): 1 far from the limits, towards 0 at them.
Eigen::VectorXd joint_limit_weights(const std::vector<JointLimits>& limits,
                                    const Eigen::VectorXd& q, const std::vector<int>& joints);

/// Extended manipulability in [0, 1]: the isotropy (smallest over largest singular value) of the
/// Jacobian with each column scaled by its joint's penalty weight. 0 at a singularity or a limit.
double extended_manipulability(const Eigen::MatrixXd& J, const Eigen::VectorXd& weights);

}  // namespace afford::robot
