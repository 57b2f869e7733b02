#include <afford/robot/leg_ik.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace afford::robot {
namespace {

constexpr double kPosTol = 1e-6;  // m: what "reaches" means
constexpr double kRotTol = 1e-5;  // rad
// Iteration budgets: from an arbitrary start (no closed form), and from the closed form's clamped
// solution (a good guess: it either converges in a few steps or the target is outside the limits).
constexpr int kNumericIterations = 400;
constexpr int kRefineIterations = 30;

bool within(const JointLimits& l, double v) {
  return v >= l.lower - 1e-12 && v <= l.upper + 1e-12;
}

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& X,
                                       const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - X.translation();
  const Eigen::AngleAxisd aa(target.linear() * X.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

}  // namespace

LegIK::LegIK(const RobotModel& model, const RobotDescription& description, const std::string& foot,
             const std::string& other_foot) {
  const auto& e = description.end_effector(foot);
  const auto& o = description.end_effector(other_foot);
  foot_link_ = e.link;
  X_LE_ = e.X_LE;
  // Up from the foot until a link that also carries the other foot.
  std::vector<int> path;
  for (int l = foot_link_; l >= 0; l = model.links()[static_cast<std::size_t>(l)].parent) {
    if (model.is_ancestor(l, o.link)) {
      base_link_ = l;
      break;
    }
    path.push_back(l);
  }
  if (base_link_ < 0) {
    throw ModelError(
        fmt::format("{}: feet '{}' and '{}' share no link", description.source, foot, other_foot));
  }
  std::reverse(path.begin(), path.end());  // hip to ankle
  for (int l : path) {
    const Link& link = model.links()[static_cast<std::size_t>(l)];
    if (link.joint_type == JointType::fixed) continue;
    if (link.is_mimic) {
      throw ModelError(fmt::format("{}: leg of '{}' has a mimic joint '{}'", description.source,
                                   foot, link.joint_name));
    }
    joints_.push_back(link.q_index);
    joint_links_.push_back(l);
  }
  if (joints_.size() < 6) {
    throw ModelError(fmt::format("{}: the leg of '{}' has {} joints; placing a foot needs 6",
                                 description.source, foot, joints_.size()));
  }
  if (joints_.size() == 6) detect_closed_form(model);
}

void LegIK::detect_closed_form(const RobotModel& model) {
  const char pattern[6] = {'z', 'x', 'y', 'y', 'y', 'x'};
  bool ok = true;
  const auto& L = [&](int k) -> const Link& {
    return model.links()[static_cast<std::size_t>(joint_links_[static_cast<std::size_t>(k)])];
  };
  for (int k = 0; k < 6 && ok; ++k) {
    const Link& l = L(k);
    ok = l.joint_type == JointType::revolute && l.axis_k == pattern[k] - 'x' && l.axis_sign > 0 &&
         l.R_PJ_is_identity;
  }
  // Links between the joints (none expected) would need fixed, unrotated frames too.
  for (int l = foot_link_; ok && l != base_link_;
       l = model.links()[static_cast<std::size_t>(l)].parent) {
    ok = model.links()[static_cast<std::size_t>(l)].R_PJ_is_identity;
  }
  if (ok) {
    const Eigen::Vector3d roll_off = L(1).p_PJ, pitch_off = L(2).p_PJ, knee_off = L(3).p_PJ,
                          ankle_off = L(4).p_PJ, aroll_off = L(5).p_PJ;
    const auto on_z = [](const Eigen::Vector3d& v) {
      return std::abs(v.x()) < 1e-12 && std::abs(v.y()) < 1e-12;
    };
    ok = on_z(roll_off) && pitch_off.norm() < 1e-12 && on_z(knee_off) && knee_off.z() < 0 &&
         on_z(ankle_off) && ankle_off.z() < 0 && aroll_off.norm() < 1e-12;
    // The hip yaw joint must hang directly from the base (through unrotated fixed links).
    Eigen::Vector3d p = L(0).p_PJ;
    for (int l = L(0).parent; ok && l != base_link_;
         l = model.links()[static_cast<std::size_t>(l)].parent) {
      const Link& f = model.links()[static_cast<std::size_t>(l)];
      ok = f.joint_type == JointType::fixed;
      p += f.p_PJ;
    }
    if (ok) {
      closed_form_ = true;
      p_base_hip_ = p + roll_off;
      thigh_ = -knee_off.z();
      shank_ = -ankle_off.z();
      // TCP relative to the ankle-roll link: through fixed links below it.
      Eigen::Isometry3d X = X_LE_;
      for (int l = foot_link_; l != joint_links_[5];
           l = model.links()[static_cast<std::size_t>(l)].parent) {
        X = model.links()[static_cast<std::size_t>(l)].X_PJ * X;
      }
      X_ankle_E_ = X;
    }
  }
}

bool LegIK::solve(const RobotModel& model, RobotData& data, Eigen::VectorXd& q, const Root& root,
                  const Eigen::Isometry3d& X_WE, bool allow_numeric) const {
  if (model.is_ancestor(joint_links_.front(), root.link)) {
    throw ModelError("LegIK: the root frame is on the leg being placed");
  }
  // The closed form takes one branch (knee bent backwards, ankle roll within +-90 degrees); near
  // its edges the numeric solver still finds the other configurations within the limits.
  if (!closed_form_)
    return allow_numeric && solve_numeric(model, data, q, root, X_WE, q, kNumericIterations);
  Eigen::VectorXd seed = q;
  switch (solve_closed_form(model, data, q, root, X_WE, seed)) {
    case ClosedForm::solved:
      return true;
    case ClosedForm::out_of_reach:
      return false;  // longer than the stretched leg: no branch helps
    default:
      return allow_numeric && solve_numeric(model, data, q, root, X_WE, seed, kRefineIterations);
  }
}

LegIK::ClosedForm LegIK::solve_closed_form(const RobotModel& model, RobotData& data,
                                           Eigen::VectorXd& q, const Root& root,
                                           const Eigen::Isometry3d& X_WE,
                                           Eigen::VectorXd& seed) const {
  forward_kinematics(model, data, q, root);
  const Eigen::Isometry3d X_WBase = frame_pose(model, data, base_link_);
  // Target ankle frame in the base frame.
  const Eigen::Isometry3d X_BaseA = X_WBase.inverse() * X_WE * X_ankle_E_.inverse();
  const Eigen::Matrix3d R_A = X_BaseA.linear();
  // Vector from the ankle to the hip centre, in the ankle (foot) frame.
  const Eigen::Vector3d r = R_A.transpose() * (p_base_hip_ - X_BaseA.translation());
  const double C = r.norm();
  const double A = thigh_, B = shank_;
  const double cos_knee = (C * C - A * A - B * B) / (2 * A * B);
  if (cos_knee > 1 + 1e-12 || cos_knee < -1 - 1e-12) return ClosedForm::out_of_reach;
  const double knee = std::acos(std::clamp(cos_knee, -1.0, 1.0));  // >= 0: the knee bends backwards
  // Angle at the ankle between the shank and the ankle-hip line.
  const double alpha = std::asin(std::clamp(A * std::sin(knee) / C, -1.0, 1.0));
  const double ankle_roll = std::atan2(r.y(), r.z());
  const double ankle_pitch =
      -std::atan2(r.x(), std::copysign(std::hypot(r.y(), r.z()), r.z())) - alpha;
  // Hip rotation: R_base_thigh = Rz(yaw) Rx(roll) Ry(pitch) = R_A Rx(-ankle_roll) Ry(-(ankle_pitch
  // + knee)).
  const Eigen::Matrix3d R =
      R_A * Eigen::AngleAxisd(-ankle_roll, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::AngleAxisd(-(ankle_pitch + knee), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double yaw = std::atan2(-R(0, 1), R(1, 1));
  const double roll = std::atan2(R(2, 1), -R(0, 1) * std::sin(yaw) + R(1, 1) * std::cos(yaw));
  const double pitch = std::atan2(-R(2, 0), R(2, 2));
  const double sol[6] = {yaw, roll, pitch, knee, ankle_pitch, ankle_roll};
  bool in_limits = true;
  for (int k = 0; k < 6; ++k) {
    const int j = joints_[static_cast<std::size_t>(k)];
    const auto& lim = model.limits()[static_cast<std::size_t>(j)];
    in_limits = in_limits && within(lim, sol[k]);
    seed[j] = std::clamp(sol[k], lim.lower, lim.upper);  // the numeric refinement starts here
  }
  if (!in_limits) return ClosedForm::other;
  // Verify (the formula has no branch for a target behind a singular pose): FK must agree.
  forward_kinematics(model, data, seed, root);
  const auto e = pose_error(frame_pose(model, data, foot_link_) * X_LE_, X_WE);
  if (e.head<3>().norm() > kPosTol || e.tail<3>().norm() > kRotTol) return ClosedForm::other;
  q = seed;
  return ClosedForm::solved;
}

bool LegIK::solve_numeric(const RobotModel& model, RobotData& data, Eigen::VectorXd& q,
                          const Root& root, const Eigen::Isometry3d& X_WE,
                          const Eigen::VectorXd& start, int iterations) const {
  // Levenberg-Marquardt on the leg joints: damped least squares whose damping shrinks while steps
  // succeed (fast, Gauss-Newton-like convergence near the solution) and grows when they fail (safe
  // near singular, straight-knee poses). Steps are clamped to the joint limits.
  constexpr double kLambda0 = 1e-2, kLambdaMin = 1e-10, kLambdaMax = 1e4;
  Eigen::VectorXd qn = start;
  Jacobian6 J;
  const int n = static_cast<int>(joints_.size());
  Eigen::MatrixXd Jl(6, n);
  const auto error_at = [&](const Eigen::VectorXd& qq) {
    forward_kinematics(model, data, qq, root);
    return pose_error(frame_pose(model, data, foot_link_) * X_LE_, X_WE);
  };
  auto e = error_at(qn);
  double lambda = kLambda0;
  for (int it = 0; it < iterations; ++it) {
    if (e.head<3>().norm() < kPosTol && e.tail<3>().norm() < kRotTol) {
      q = qn;
      return true;
    }
    frame_jacobian(model, data, foot_link_, J, X_LE_.translation());
    for (int k = 0; k < n; ++k) Jl.col(k) = J.col(joints_[static_cast<std::size_t>(k)]);
    const Eigen::Matrix<double, 6, 6> JJt =
        Jl * Jl.transpose() + lambda * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::VectorXd dq = Jl.transpose() * JJt.ldlt().solve(e);
    Eigen::VectorXd qt = qn;
    for (int k = 0; k < n; ++k) {
      const int j = joints_[static_cast<std::size_t>(k)];
      const auto& lim = model.limits()[static_cast<std::size_t>(j)];
      qt[j] = std::clamp(qn[j] + dq[k], lim.lower, lim.upper);
    }
    const auto et = error_at(qt);
    if (et.squaredNorm() < e.squaredNorm()) {
      qn = qt;
      e = et;
      lambda = std::max(lambda * 0.3, kLambdaMin);
    } else {
      lambda *= 4;
      if (lambda > kLambdaMax) break;  // no step helps: a local minimum (or out of reach)
      forward_kinematics(model, data, qn, root);  // the Jacobian is taken at qn again
    }
  }
  return false;
}

}  // namespace afford::robot
