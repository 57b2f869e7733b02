#pragma once
// Support polygon and the stability index of Eq. 2 of the paper.
#include <vector>

#include <Eigen/Core>

namespace afford::robot {

/// Convex polygon in the ground plane (world x, y), vertices counter-clockwise.
struct SupportPolygon {
  std::vector<Eigen::Vector2d> vertices;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< area centroid (x_center of Eq. 2)
  double centroid_depth = 0;                           ///< distance of the centroid to the border
  double area = 0;
};

/// Convex hull (Andrew's monotone chain), counter-clockwise, collinear points dropped.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

/// The polygon of contact points projected on the ground (their x, y). Needs 3 non-collinear
/// points for a non-zero area; with fewer the polygon is degenerate and every index is 0.
SupportPolygon support_polygon(const std::vector<Eigen::Vector3d>& contacts_W);

/// Signed distance of p to the polygon border: positive inside, negative outside.
double signed_distance(const SupportPolygon& polygon, const Eigen::Vector2d& p);

/// Eq. 2: distance of the projected CoM to the border over that of the centroid, 0 outside,
/// clamped to [0, 1].
double stability_index(const SupportPolygon& polygon, const Eigen::Vector2d& com_xy);

/// The polygon shrunk by a margin (each edge moved inward), for stability constraints in IK.
SupportPolygon shrink(const SupportPolygon& polygon, double margin);

}  // namespace afford::robot
