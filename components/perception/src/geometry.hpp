#pragma once
// Internal pieces of the segmentation: plane outlines and the cylinder search.
#include <cstdint>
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

/// Finds cylinders among the valid pixels that no plane explains (label < 0) or that belong to a
/// tentative plane (a narrow strip, which may be the side of a cylinder seen as locally flat) and
/// appends them to `prims`; their inliers get the new primitive's index in `label`.
void find_cylinders(const Cloud& cloud, const Eigen::Vector3d& up_S,
                    const std::vector<uint8_t>& valid, const std::vector<float>& range,
                    std::vector<int32_t>& label, std::vector<Primitive>& prims,
                    const std::vector<bool>& tentative, const SegmentationParams& P,
                    std::vector<int32_t>& comp_scratch, std::vector<int32_t>& queue_scratch);

}  // namespace afford::perception
