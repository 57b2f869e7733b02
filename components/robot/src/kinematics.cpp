#include <afford/robot/kinematics.hpp>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace afford::robot {

RobotData::RobotData(const RobotModel& model)
    : R_BL(model.links().size(), Eigen::Matrix3d::Identity()),
      p_BL(model.links().size(), Eigen::Vector3d::Zero()),
      a_B(model.links().size(), Eigen::Vector3d::Zero()),
      sin_q(model.links().size(), 0.0),
      cos_q(model.links().size(), 1.0),
      subtree_mass(model.links().size(), 0.0),
      subtree_mc_B(model.links().size(), Eigen::Vector3d::Zero()) {}

double joint_value(const Link& l, const Eigen::VectorXd& q) {
  if (l.q_index < 0) return 0.0;
  const double v = q[l.q_index];
  return l.is_mimic ? l.mimic_multiplier * v + l.mimic_offset : v;
}

namespace {

// sin and cos together. Range reduction by pi/2 (Cody and Waite: pi/2 split in two doubles so that
// n * pi/2 is exact for |n| < 2^26), then Taylor series on [-pi/4, pi/4] to x^15 and x^16, whose
// remainders are below 5e-17: as exact as std::sin/std::cos for joint angles (|x| < 1e6), and about
// 3x faster than the pair of libm calls, which dominated forward kinematics.
}  // namespace

void detail::fast_sincos(double x, double& s, double& c) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPio2Hi = 1.57079632673412561417;      // pi/2 to 33 bits
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  // Round to nearest by the 1.5 * 2^52 trick (std::nearbyint is a libm call without SSE4.1).
  constexpr double kRound = 6755399441055744.0;
  const double n = (x * kTwoOverPi + kRound) - kRound;
  const double r = (x - n * kPio2Hi) - n * kPio2Lo;
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  // Estrin's scheme for sum (-1)^k r^(2k+1)/(2k+1)! (k <= 7) and sum (-1)^k r^(2k)/(2k)! (k <= 8):
  // independent pairs instead of one long Horner chain, whose latency bounded the whole FK.
  constexpr double s0 = 1, s1 = -1.0 / 6, s2 = 1.0 / 120, s3 = -1.0 / 5040, s4 = 1.0 / 362880,
                   s5 = -1.0 / 39916800, s6 = 1.0 / 6227020800, s7 = -1.0 / 1307674368000;
  constexpr double c0 = 1, c1 = -0.5, c2 = 1.0 / 24, c3 = -1.0 / 720, c4 = 1.0 / 40320,
                   c5 = -1.0 / 3628800, c6 = 1.0 / 479001600, c7 = -1.0 / 87178291200,
                   c8 = 1.0 / 20922789888000;
  const double sr =
      r * ((s0 + s1 * r2) + r4 * (s2 + s3 * r2) + r8 * ((s4 + s5 * r2) + r4 * (s6 + s7 * r2)));
  const double cr =
      (c0 + c1 * r2) + r4 * (c2 + c3 * r2) + r8 * ((c4 + c5 * r2) + r4 * (c6 + c7 * r2) + r8 * c8);
  // Quadrant without branches (random joint angles would mispredict a switch half the time).
  const auto quadrant = static_cast<long long>(n);
  const bool swap = (quadrant & 1) != 0;
  const double a = swap ? cr : sr, b = swap ? sr : cr;
  s = (quadrant & 2) != 0 ? -a : a;
  c = ((quadrant + 1) & 2) != 0 ? -b : b;
}

namespace {
using detail::fast_sincos;

// R * v written out: Eigen 3.4 calls an out-of-line kernel for a 3x3 by 3x1 product here.
inline Eigen::Vector3d mul(const Eigen::Matrix3d& R, const Eigen::Vector3d& v) {
  return R.col(0) * v.x() + R.col(1) * v.y() + R.col(2) * v.z();
}

// out = R * Rot(axis, angle); axis-aligned axes mix two columns.
inline void rotate_about_axis(const Eigen::Matrix3d& R, const KinematicStep& l, double s, double c,
                              Eigen::Matrix3d& out) {
  if (l.axis_k >= 0) {
    const int k = l.axis_k, i = (k + 1) % 3, j = (k + 2) % 3;
    const double sk = l.axis_sign * s;
    out.col(k) = R.col(k);
    out.col(i) = c * R.col(i) + sk * R.col(j);
    out.col(j) = c * R.col(j) - sk * R.col(i);
    return;
  }
  // Rodrigues: Rot = c I + s [a]x + (1 - c) a a^T.
  const Eigen::Vector3d& a = l.axis_J;
  Eigen::Matrix3d K;
  K << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  out.noalias() = R * (c * Eigen::Matrix3d::Identity() + s * K + (1 - c) * a * a.transpose());
}

}  // namespace

void forward_kinematics(const RobotModel& model, RobotData& d, const Eigen::VectorXd& q,
                        const Root& root) {
  if (q.size() != model.dof()) {
    throw std::invalid_argument(fmt::format("robot '{}': q has {} values, the model has {} joints",
                                            model.name(), q.size(), model.dof()));
  }
  if (!q.allFinite())
    throw std::invalid_argument(fmt::format("robot '{}': q has a non-finite value", model.name()));
  const auto& steps = model.steps();
  const std::size_t n = steps.size();
  // Every joint's sine and cosine first: independent of each other, they pipeline, where inside
  // the tree walk their latency would add up along each limb.
  for (std::size_t i = 0; i < n; ++i) {
    if (steps[i].revolute()) fast_sincos(steps[i].value(q), d.sin_q[i], d.cos_q[i]);
  }
  d.mc_B.setZero();
  for (std::size_t i = 0; i < n; ++i) {
    const KinematicStep& l = steps[i];
    if (l.lazy) continue;
    if (l.parent < 0) {
      d.R_BL[i].setIdentity();
      d.p_BL[i].setZero();
    } else {
      const auto p = static_cast<std::size_t>(l.parent);
      // The joint frame's orientation: the parent's, or a product when the URDF origin rotates.
      Eigen::Matrix3d R_tmp;
      if (!l.R_PJ_is_identity) R_tmp.noalias() = d.R_BL[p] * l.R_PJ;
      const Eigen::Matrix3d& R_BJ = l.R_PJ_is_identity ? d.R_BL[p] : R_tmp;
      d.p_BL[i] = mul(d.R_BL[p], l.p_PJ) + d.p_BL[p];
      switch (l.joint_type) {
        case JointType::fixed:
          d.R_BL[i] = R_BJ;
          break;
        case JointType::revolute:
        case JointType::continuous:
          d.a_B[i] = l.axis_k >= 0 ? Eigen::Vector3d(l.axis_sign * R_BJ.col(l.axis_k))
                                   : mul(R_BJ, l.axis_J);
          rotate_about_axis(R_BJ, l, d.sin_q[i], d.cos_q[i], d.R_BL[i]);
          break;
        case JointType::prismatic:
          d.a_B[i] = mul(R_BJ, l.axis_J);
          d.R_BL[i] = R_BJ;
          d.p_BL[i] += d.a_B[i] * l.value(q);
          break;
      }
    }
    if (l.mass > 0) d.mc_B += l.mass * (mul(d.R_BL[i], l.com_L) + d.p_BL[i]);
  }
  d.root = root;
  // X_WB = X_WR * X_RB, X_RB = inverse of the root link's pose in B.
  d.X_WB = root.X_WR * pose_in_root_frame(model, d, root.link).inverse();
}

Eigen::Isometry3d pose_in_root_frame(const RobotModel& model, const RobotData& d, int link) {
  const KinematicStep& st = model.steps()[static_cast<std::size_t>(link)];
  const auto a = static_cast<std::size_t>(st.anchor);
  Eigen::Isometry3d X_BA = Eigen::Isometry3d::Identity();
  X_BA.linear() = d.R_BL[a];
  X_BA.translation() = d.p_BL[a];
  return st.lazy ? X_BA * st.X_AL : X_BA;
}

Eigen::Isometry3d frame_pose(const RobotModel& model, const RobotData& d, int link) {
  return d.X_WB * pose_in_root_frame(model, d, link);
}

Eigen::Vector3d center_of_mass(const RobotModel& model, RobotData& d) {
  return d.X_WB * (d.mc_B / model.total_mass());
}

void frame_jacobian(const RobotModel& model, const RobotData& d, int frame, Jacobian6& J,
                    const Eigen::Vector3d& p_LP_L) {
  J.setZero(6, model.dof());
  const Eigen::Vector3d p_BP = pose_in_root_frame(model, d, frame) * p_LP_L;
  const int r = d.root.link;
  const auto& links = model.links();
  for (std::size_t j = 0; j < links.size(); ++j) {
    const Link& l = links[j];
    if (l.q_index < 0 || l.joint_type == JointType::fixed) continue;
    const bool moves_frame = model.is_ancestor(static_cast<int>(j), frame);
    const bool moves_root = model.is_ancestor(static_cast<int>(j), r);
    if (moves_frame == moves_root) continue;  // both or neither: no relative motion
    // With the root fixed, a joint on the root's path turns the rest of the robot the other way.
    const double sign = (moves_frame ? 1.0 : -1.0) * (l.is_mimic ? l.mimic_multiplier : 1.0);
    const Eigen::Vector3d& z = d.a_B[j];
    if (l.joint_type == JointType::prismatic) {
      J.block<3, 1>(0, l.q_index) += sign * z;
    } else {
      J.block<3, 1>(0, l.q_index) += sign * z.cross(p_BP - d.p_BL[j]);
      J.block<3, 1>(3, l.q_index) += sign * z;
    }
  }
  const Eigen::Matrix3d R_WB = d.X_WB.linear();
  J.topRows<3>() = R_WB * J.topRows<3>();
  J.bottomRows<3>() = R_WB * J.bottomRows<3>();
}

void com_jacobian(const RobotModel& model, RobotData& d, Jacobian3& J) {
  const auto& links = model.links();
  const auto& steps = model.steps();
  const std::size_t n = links.size();
  // Subtree sums, children before parents (reverse topological order). Lazy links' masses are in
  // their anchors'.
  for (std::size_t i = 0; i < n; ++i) {
    const double m = steps[i].mass;
    d.subtree_mass[i] = m;
    d.subtree_mc_B[i] = m > 0 ? Eigen::Vector3d(m * (mul(d.R_BL[i], steps[i].com_L) + d.p_BL[i]))
                              : Eigen::Vector3d::Zero();
  }
  for (std::size_t i = n; i-- > 1;) {
    const int p = links[i].parent;
    if (p < 0) continue;
    d.subtree_mass[static_cast<std::size_t>(p)] += d.subtree_mass[i];
    d.subtree_mc_B[static_cast<std::size_t>(p)] += d.subtree_mc_B[i];
  }
  const double M = model.total_mass();
  const Eigen::Vector3d mc_total = d.subtree_mc_B[0];
  J.setZero(3, model.dof());
  const int r = d.root.link;
  for (std::size_t j = 0; j < n; ++j) {
    const Link& l = links[j];
    if (l.q_index < 0 || l.joint_type == JointType::fixed) continue;
    // The moving part: the joint's subtree, or with the root inside it, everything else (reversed).
    const bool root_inside = model.is_ancestor(static_cast<int>(j), r);
    const double m = root_inside ? M - d.subtree_mass[j] : d.subtree_mass[j];
    const Eigen::Vector3d mc =
        root_inside ? Eigen::Vector3d(mc_total - d.subtree_mc_B[j]) : d.subtree_mc_B[j];
    const double sign = (root_inside ? -1.0 : 1.0) * (l.is_mimic ? l.mimic_multiplier : 1.0) / M;
    const Eigen::Vector3d& z = d.a_B[j];
    if (l.joint_type == JointType::prismatic) {
      J.col(l.q_index) += sign * m * z;
    } else {
      J.col(l.q_index) += sign * z.cross(mc - m * d.p_BL[j]);
    }
  }
  J = d.X_WB.linear() * J;
}

}  // namespace afford::robot
