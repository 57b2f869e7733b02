#include <afford/sim/robot_sim.hpp>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include <afford/robot/stance.hpp>

namespace afford::sim {
namespace {

constexpr double kDamping = 1e-3;         // DLS lambda^2: well below the arm's singular values
constexpr double kOrientationGain = 5.0;  // 1/s: orientation error corrected in ~0.2 s
constexpr double kDefaultSpeed = 1.0;     // rad/s where the URDF gives no speed limit

}  // namespace

RobotSim::RobotSim(const robot::Robot& robot, const Eigen::Isometry3d& X_WS, double speed_scale)
    : robot_(robot), X_WS_(X_WS), speed_scale_(speed_scale), data_(robot.model) {
  if (!(speed_scale > 0 && speed_scale <= 1))
    throw std::invalid_argument("speed_scale must be in (0, 1]");
  root_ = robot::stance_root(robot, X_WS);
  const int n = robot.model.dof();
  v_max_.resize(n);
  for (int j = 0; j < n; ++j) {
    const double v = robot.model.limits()[j].velocity;
    v_max_[j] = speed_scale * (std::isfinite(v) && v > 0 ? v : kDefaultSpeed);
  }
  qd_ = Eigen::VectorXd::Zero(n);
  set_q(robot.description.rest_posture);
}

void RobotSim::set_q(const Eigen::VectorXd& q) {
  if (q.size() != robot_.model.dof() || !q.allFinite())
    throw std::invalid_argument(
        fmt::format("a configuration has {} finite values", robot_.model.dof()));
  q_ = q;
  for (int j = 0; j < q_.size(); ++j)
    q_[j] = std::clamp(q_[j], robot_.model.limits()[j].lower, robot_.model.limits()[j].upper);
}

void RobotSim::follow(std::vector<TrajectoryPoint> points) {
  const auto& names = robot_.model.joint_names();
  double t_prev = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (p.q.size() != robot_.model.dof() || !p.q.allFinite())
      throw std::invalid_argument(
          fmt::format("trajectory point {}: give {} finite joint values", i, robot_.model.dof()));
    if (!(p.time_from_start_s > t_prev) && !(i == 0 && p.time_from_start_s >= 0))
      throw std::invalid_argument(fmt::format("trajectory point {}: times must increase", i));
    for (int j = 0; j < p.q.size(); ++j) {
      const auto& l = robot_.model.limits()[j];
      if (p.q[j] < l.lower - 1e-9 || p.q[j] > l.upper + 1e-9)
        throw std::invalid_argument(
            fmt::format("trajectory point {}: {} = {:.4f} outside [{:.4f}, {:.4f}]", i, names[j],
                        p.q[j], l.lower, l.upper));
    }
    t_prev = p.time_from_start_s;
  }
  points_.clear();
  points_.push_back({q_, 0.0});
  points_.insert(points_.end(), points.begin(), points.end());
  t_ = 0;
  motion_ = points.empty() ? Motion::idle : Motion::trajectory;
}

void RobotSim::move_cartesian(const std::string& end_effector, const Eigen::Vector3d& v_W,
                              double duration_s, const std::vector<int>& joints) {
  (void)robot_.description.end_effector(end_effector);  // throws ModelError for an unknown one
  if (!v_W.allFinite() || !(duration_s >= 0))
    throw std::invalid_argument("a Cartesian motion needs a finite velocity and duration");
  if (joints.empty()) throw std::invalid_argument("a Cartesian motion needs joints to move");
  for (int j : joints)
    if (j < 0 || j >= robot_.model.dof())
      throw std::invalid_argument(fmt::format("joint index {} out of range", j));
  for (size_t k = 0; k < robot_.description.end_effectors.size(); ++k)
    if (robot_.description.end_effectors[k].name == end_effector) eef_ = static_cast<int>(k);
  v_W_ = v_W;
  remaining_s_ = duration_s;
  joints_ = joints;
  X_WE_goal_ = X_WE(end_effector);
  blocked_ = false;
  motion_ = duration_s > 0 ? Motion::cartesian : Motion::idle;
}

void RobotSim::stop() {
  motion_ = Motion::idle;
  qd_.setZero();
}

Eigen::Isometry3d RobotSim::X_WE(const std::string& end_effector) const {
  const auto& eef = robot_.description.end_effector(end_effector);
  robot::forward_kinematics(robot_.model, data_, q_, root_);
  return robot::frame_pose(robot_.model, data_, eef.link) * eef.X_LE;
}

std::vector<Eigen::Isometry3d> RobotSim::tcp_poses() const {
  robot::forward_kinematics(robot_.model, data_, q_, root_);
  std::vector<Eigen::Isometry3d> out;
  for (const auto& e : robot_.description.end_effectors)
    out.push_back(robot::frame_pose(robot_.model, data_, e.link) * e.X_LE);
  return out;
}

void RobotSim::step(double dt) {
  if (!(dt > 0)) return;
  const int n = robot_.model.dof();
  Eigen::VectorXd q_next = q_;
  if (motion_ == Motion::trajectory) {
    t_ += dt;
    // The desired configuration at t_ on the polyline, then a speed-limited step towards it.
    size_t i = 1;
    while (i + 1 < points_.size() && points_[i].time_from_start_s < t_) ++i;
    const auto& a = points_[i - 1];
    const auto& b = points_[i];
    const double s = std::clamp(
        (t_ - a.time_from_start_s) / (b.time_from_start_s - a.time_from_start_s), 0.0, 1.0);
    const Eigen::VectorXd q_d = a.q + s * (b.q - a.q);
    for (int j = 0; j < n; ++j)
      q_next[j] = q_[j] + std::clamp(q_d[j] - q_[j], -v_max_[j] * dt, v_max_[j] * dt);
    if (t_ >= points_.back().time_from_start_s &&
        (q_next - points_.back().q).cwiseAbs().maxCoeff() < 1e-9)
      motion_ = Motion::idle;
  } else if (motion_ == Motion::cartesian) {
    const auto& eef = robot_.description.end_effectors[eef_];
    const double h = std::min(dt, remaining_s_);
    X_WE_goal_.translation() += v_W_ * h;
    robot::forward_kinematics(robot_.model, data_, q_, root_);
    const Eigen::Isometry3d X = robot::frame_pose(robot_.model, data_, eef.link) * eef.X_LE;
    robot::Jacobian6 J;
    robot::frame_jacobian(robot_.model, data_, eef.link, J, eef.X_LE.translation());
    // Twist that tracks the moving goal: its velocity plus the error, orientation held.
    Eigen::Matrix<double, 6, 1> v;
    v.head<3>() = v_W_ + (X_WE_goal_.translation() - X.translation()) / dt;
    const Eigen::AngleAxisd err(X_WE_goal_.linear() * X.linear().transpose());
    v.tail<3>() = kOrientationGain * err.angle() * err.axis();
    Eigen::MatrixXd Js(6, joints_.size());
    for (size_t k = 0; k < joints_.size(); ++k) Js.col(static_cast<long>(k)) = J.col(joints_[k]);
    const Eigen::Matrix<double, 6, 6> A =
        Js * Js.transpose() + kDamping * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::VectorXd qd_sub = Js.transpose() * A.ldlt().solve(v);
    // Uniform scaling keeps the direction when a joint would exceed its speed.
    double scale = 1;
    for (size_t k = 0; k < joints_.size(); ++k)
      scale = std::min(
          scale, v_max_[joints_[k]] / std::max(std::abs(qd_sub[static_cast<long>(k)]), 1e-12));
    qd_sub *= scale;
    blocked_ = scale < 1;
    for (size_t k = 0; k < joints_.size(); ++k) {
      const int j = joints_[k];
      const auto& l = robot_.model.limits()[j];
      const double next = q_[j] + qd_sub[static_cast<long>(k)] * h;
      if (next <= l.lower || next >= l.upper) blocked_ = true;
      q_next[j] = std::clamp(next, l.lower, l.upper);
    }
    remaining_s_ -= h;
    if (remaining_s_ <= 0) motion_ = Motion::idle;
  }
  qd_ = (q_next - q_) / dt;
  q_ = q_next;
}

}  // namespace afford::sim
