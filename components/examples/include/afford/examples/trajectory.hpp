#pragma once
// The talker's motion: a point on a horizontal circle (a stand-in for a moving end effector).
#include <array>

namespace afford::examples {

struct CirclePose {
  std::array<double, 3> p_WP_W;  ///< position of the point P in the world frame W, metres
  std::array<double, 4> q_WP;  ///< orientation of P in W as (x, y, z, w): heading along the tangent
};

/// Pose at time t_s on a circle of radius_m about the world z axis at height_m, angular speed
/// omega.
CirclePose circle_pose(double t_s, double radius_m, double height_m, double omega_rad_per_s);

}  // namespace afford::examples
