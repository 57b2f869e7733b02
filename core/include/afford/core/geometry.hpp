#pragma once
// Small geometry helpers shared by components (Eigen only).
#include <algorithm>
#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afford {

/// R = Rz(yaw) Ry(pitch) Rx(roll), as URDF's rpy (radians).
inline Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// The optical frame (x right, y down, z forward) of a camera at p_AC looking at p_AT, in a frame A
/// whose z is up; the image's "up" is as close to +z_A as possible. Throws std::invalid_argument
/// when the target is the position or straight above or below it.
inline Eigen::Isometry3d look_at(const Eigen::Vector3d& p_AC, const Eigen::Vector3d& p_AT) {
  const Eigen::Vector3d forward = p_AT - p_AC;
  if (forward.norm() < 1e-9)
    throw std::invalid_argument("look_at: the target is the camera position");
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d right = z.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-6)
    throw std::invalid_argument(
        "look_at: the camera looks straight up or down (image up is undefined)");
  const Eigen::Vector3d x = right.normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = p_AC;
  return X;
}

/// The distance of p from the segment a-b, in any dimension (Eigen vectors of one type).
template <class Vector>
double segment_distance(const Vector& p, const Vector& a, const Vector& b) {
  const Vector ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace afford
