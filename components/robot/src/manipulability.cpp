#include <afford/robot/manipulability.hpp>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace afford::robot {

double yoshikawa(const Eigen::MatrixXd& J) {
  const double d = (J * J.transpose()).determinant();
  return d > 0 ? std::sqrt(d) : 0.0;
}

Eigen::VectorXd joint_limit_weights(const std::vector<JointLimits>& limits,
                                    const Eigen::VectorXd& q, const std::vector<int>& joints) {
  Eigen::VectorXd w(static_cast<Eigen::Index>(joints.size()));
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const auto& l = limits[static_cast<std::size_t>(joints[k])];
    const double t = q[joints[k]];
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.upper <= l.lower) {
      w[static_cast<Eigen::Index>(k)] = 1.0;
      continue;
    }
    const double a = t - l.lower, b = l.upper - t, range = l.upper - l.lower;
    if (a <= 0 || b <= 0) {
      w[static_cast<Eigen::Index>(k)] = 0.0;
      continue;
    }
    // |dH/dq| of H = range^2 / (4 a b): 0 at mid-range, infinite at a limit.
    const double grad = range * range * std::abs(b - a) / (4.0 * a * a * b * b);
    w[static_cast<Eigen::Index>(k)] = 1.0 / std::sqrt(1.0 + grad);
  }
  return w;
}

double extended_manipulability(const Eigen::MatrixXd& J, const Eigen::VectorXd& weights) {
  const Eigen::MatrixXd Jw = J * weights.asDiagonal();
  // Singular values from the eigenvalues of the small Gram matrix (6x6 for a whole-body Jacobian):
  // the same ratio as an SVD of the 6 x 31 matrix, at a tenth of the cost.
  const Eigen::MatrixXd G = Jw.rows() <= Jw.cols() ? Eigen::MatrixXd(Jw * Jw.transpose())
                                                   : Eigen::MatrixXd(Jw.transpose() * Jw);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G, Eigen::EigenvaluesOnly);
  const auto& ev = eig.eigenvalues();  // ascending
  if (ev.size() == 0 || ev[ev.size() - 1] <= 0) return 0.0;
  return std::sqrt(std::max(0.0, ev[0]) / ev[ev.size() - 1]);
}

}  // namespace afford::robot
