#pragma once
// Eigen <-> IDL conversions of common.idl's geometry (for processes and tools; algorithms use
// Eigen).
#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/msg/common.h>

namespace afford::msg {

inline Vector3 to_msg(const Eigen::Vector3d& v) {
  Vector3 o;
  o.x(v.x());
  o.y(v.y());
  o.z(v.z());
  return o;
}

inline Pose to_msg(const Eigen::Isometry3d& X) {
  Pose p;
  p.position(to_msg(Eigen::Vector3d(X.translation())));
  const Eigen::Quaterniond q(X.linear());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  p.orientation().w(q.w());
  return p;
}

inline Eigen::Vector3d from_msg(const Vector3& v) {
  return {v.x(), v.y(), v.z()};
}

/// Throws std::invalid_argument for a non-finite position or a zero quaternion.
inline Eigen::Isometry3d from_msg(const Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = from_msg(p.position());
  const Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(),
                             p.orientation().z());
  if (!X.translation().allFinite() || !(q.norm() > 1e-9) || !q.coeffs().allFinite()) {
    throw std::invalid_argument("pose is not finite or its quaternion is zero");
  }
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

/// A wrench as [F; T] (N, N m).
inline Wrench wrench_to_msg(const Eigen::Matrix<double, 6, 1>& w) {
  Wrench m;
  m.force(to_msg(Eigen::Vector3d(w.head<3>())));
  m.torque(to_msg(Eigen::Vector3d(w.tail<3>())));
  return m;
}

inline Eigen::Matrix<double, 6, 1> from_msg(const Wrench& m) {
  Eigen::Matrix<double, 6, 1> w;
  w << from_msg(m.force()), from_msg(m.torque());
  return w;
}

}  // namespace afford::msg
