#pragma once
// A plane's outline (convex hull, minimum-area extent box, local frame) and a primitive expressed
// in another frame. Used by the segmentation and by whoever fuses primitives across views
// (afford-memory).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/perception/segmentation.hpp>

namespace afford::perception {

struct PlanarOutline {
  Eigen::Isometry3d X_SP = Eigen::Isometry3d::Identity();
  Eigen::Vector2d extent_m = Eigen::Vector2d::Zero();  // long, short
  std::vector<Eigen::Vector2d> hull_P;                 // counter-clockwise in P's xy
  double area_m2 = 0.0;
};

/// Convex hull (Boost.Geometry) of boundary points projected on the plane (centroid, unit normal n
/// toward the sensor), and the minimum-area rectangle around it (rotating over the hull's edges),
/// which gives the local frame: origin at the rectangle's centre, x along its long side, z = n.
PlanarOutline planar_outline(const std::vector<Eigen::Vector3d>& boundary_S,
                             const Eigen::Vector3d& centroid_S, const Eigen::Vector3d& n_S,
                             const Eigen::Vector3d& major_hint_S);

/// Gives a plane its outline: the local frame X_SP, the extent, the hull and its area.
void set_outline(Primitive& plane, PlanarOutline outline);

/// A plane's hull vertices in the frame its pose is in (S): X_SP * (h, 0).
std::vector<Eigen::Vector3d> hull_points(const Primitive& plane);

/// The primitive p_B (given in frame B) expressed in frame A, with X_AB frame B in A: its pose,
/// normal and offset, axis and centroid; the hull (in its own frame P) and the sizes stay.
Primitive expressed_in(const Primitive& p_B, const Eigen::Isometry3d& X_AB);

}  // namespace afford::perception
