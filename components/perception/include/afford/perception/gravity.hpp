#pragma once
// Gravity from the scene, for clouds that come without IMU data (a PCD or PLY file): the normal of
// the dominant horizontal support surface (floor, table top, stair treads), as a person would take
// it. It assumes a camera held upright to within kMaxCameraTiltDeg: its optical y points roughly
// down. A camera mounted on its side (frame x down) needs gravity given.
#include <Eigen/Core>

#include <afford/perception/cloud.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::perception {

/// How far "up" may lie from the upright camera's -y for a plane to count as a support surface
/// (deg): a head camera pitched down 60 deg at a table still sees it.
inline constexpr double kMaxCameraTiltDeg = 60.0;

struct UpEstimate {
  Eigen::Vector3d up_S =
      Eigen::Vector3d(0, -1, 0);  ///< unit, against gravity, in the cloud's frame
  bool from_scene = false;        ///< false: no support surface was seen, up_S is the upright prior
  int planes = 0;         ///< parallel support planes the estimate averages (floor, table, treads)
  double area_m2 = 0.0;   ///< their hull area
  int inliers = 0;        ///< their points
  double tilt_deg = 0.0;  ///< angle between up_S and the prior (the camera's pitch and roll)
};

/// Estimates "up" in the cloud's frame from its planes: among the planes facing the camera within
/// kMaxCameraTiltDeg of -y, the family of parallel ones (normals within params.grow_angle_deg)
/// with the most area; up is their normal, averaged by inliers. A family that holds under 5 % of
/// the valid points is no support surface; without one, up_S is the prior (from_scene false).
/// Throws InputError as Segmenter::segment does for a cloud with no valid point.
UpEstimate estimate_up(const Cloud& cloud, const SegmentationParams& params = {});

}  // namespace afford::perception
