#include <afford/robot/manipulability.hpp>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace afford::robot {

double yoshikawa(const Eigen::MatrixXd& J) {
  const double d = (J * J.transpose()).determinant();
  return d > 0 ? std::sqrt(d) : 0.0;
}

LimitPenalties joint_limit_penalties(const std::vector<JointLimits>& limits,
                                     const Eigen::VectorXd& q, const std::vector<int>& joints) {
  const auto n = static_cast<Eigen::Index>(joints.size());
  LimitPenalties p{Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& l = limits[static_cast<std::size_t>(joints[static_cast<std::size_t>(k)])];
    const double t = q[joints[static_cast<std::size_t>(k)]];
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.upper <= l.lower) continue;
    const double a = t - l.lower, b = l.upper - t, range = l.upper - l.lower;
    if (a <= 0) p.down[k] = 0.0;
    if (b <= 0) p.up[k] = 0.0;
    if (a <= 0 || b <= 0) continue;
    // dH/dq = range^2 (2 q - upper - lower) / (4 a^2 b^2): > 0 nearer the upper limit.
    const double grad = range * range * (a - b) / (4.0 * a * a * b * b);
    const double w = 1.0 / std::sqrt(1.0 + std::abs(grad));
    (grad > 0 ? p.up[k] : p.down[k]) = w;
  }
  return p;
}

namespace {

// Isotropy sigma_min / sigma_max of a wide matrix, from the eigenvalues of its Gram matrix (6 x 6
// for a twist Jacobian: the same ratio as an SVD of 6 x 31, at a tenth of the cost).
double isotropy(const Eigen::MatrixXd& A) {
  const Eigen::MatrixXd G = A.rows() <= A.cols() ? Eigen::MatrixXd(A * A.transpose())
                                                 : Eigen::MatrixXd(A.transpose() * A);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G, Eigen::EigenvaluesOnly);
  const auto& ev = eig.eigenvalues();  // ascending
  if (ev.size() == 0 || ev[ev.size() - 1] <= 0) return 0.0;
  return std::sqrt(std::max(0.0, ev[0]) / ev[ev.size() - 1]);
}

}  // namespace

double extended_manipulability(const Eigen::MatrixXd& J_in, const LimitPenalties& p,
                               double self_distance_m, const ManipulabilityParams& params) {
  Eigen::MatrixXd J = J_in;
  if (J.rows() == 6) J.bottomRows(3) *= params.rotation_scale_m;
  const auto rows = static_cast<int>(J.rows());
  Eigen::MatrixXd Jp(J.rows(), J.cols());
  double worst = 1.0;
  for (int octant = 0; octant < (1 << rows) && worst > 0; ++octant) {
    for (int i = 0; i < rows; ++i) {
      const double s = (octant >> i) & 1 ? -1.0 : 1.0;
      for (Eigen::Index j = 0; j < J.cols(); ++j)
        Jp(i, j) = J(i, j) * (s * J(i, j) > 0 ? p.up[j] : p.down[j]);
    }
    worst = std::min(worst, isotropy(Jp));
  }
  const double self =
      std::isfinite(self_distance_m)
          ? 1.0 - std::exp(-params.self_distance_gain_per_m * std::max(0.0, self_distance_m))
          : 1.0;
  return worst * self;
}

}  // namespace afford::robot
