#include <afford/examples/trajectory.hpp>

#include <cmath>

namespace afford::examples {

CirclePose circle_pose(double t_s, double radius_m, double height_m, double omega) {
  const double phi = omega * t_s;
  CirclePose p;
  p.p_WP_W = {radius_m * std::cos(phi), radius_m * std::sin(phi), height_m};
  // Heading along the tangent: yaw = phi + 90 degrees, about z.
  const double yaw = phi + M_PI / 2;
  p.q_WP = {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
  return p;
}

}  // namespace afford::examples
