#pragma once
// Ground-truth comparison of the segmentation on a rendered scene view (shared by the accuracy test
// and the benchmark).
#include <string>
#include <vector>

#include <Eigen/Core>

#include <afford/perception/segmentation.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/scene.hpp>

namespace afford::test {

/// Which ground-truth surfaces count as "visible" (the "set size" of the accuracy requirement).
struct VisibleSurfaceCriteria {
  double min_plane_area_m2 = 0.03;  ///< visible area of a planar face
  double min_plane_width_m =
      0.15;  ///< its shorter edge (table legs, door edges, a wall's underside are narrower)
  int min_plane_pixels = 400;
  int min_cylinder_pixels =
      300;                   ///< pixels of a cylinder's lateral surface (a can at 3 m has ~250)
  double max_range_m = 3.0;  ///< mean range of the surface's pixels ("at 1-3 m")
  double min_image_width_px =
      16.0;  ///< narrower everywhere in the image (a sliver seen through a gap) is not "visible"
};

struct SurfaceCheck {
  std::string name;
  bool cylinder = false;
  double range_m = 0;
  int pixels = 0;
  Eigen::Vector2d image_centre = Eigen::Vector2d::Zero();  // pixel coordinates of the visible part
  bool found = false;
  int primitive = -1;
  double normal_error_deg = 0;  // planes: normal; cylinders: axis
  double offset_error_m = 0;    // planes: distance of the face's visible centroid to the plane
  double radius_error_m = 0;    // cylinders
  double radius_signed_m = 0;   // found - true
  double axis_distance_m =
      0;            // cylinders: distance of the GT axis to the found axis at the centroid
  std::string why;  // when not found
};

struct ViewReport {
  std::vector<SurfaceCheck> checks;
  perception::SegmentationResult result;
  int found = 0;
};

/// Renders view `camera` of `scene` (noise on, fixed seed), segments it with gravity from the
/// scene, and checks every visible surface: a plane whose normal is within max_normal_deg and that
/// passes within max_offset_m of the face's visible centroid; a cylinder within max_radius_m and
/// max_axis_deg.
ViewReport check_view(const sim::Scene& scene, const std::string& camera,
                      const perception::SegmentationParams& sp, const VisibleSurfaceCriteria& crit,
                      uint64_t seed, double max_normal_deg = 3.0, double max_offset_m = 0.02,
                      double max_radius_m = 0.01, double max_axis_deg = 5.0);

/// A rendered view as a Cloud, and the scene's up vector in the camera frame.
perception::Cloud render_cloud(const sim::Scene& scene, const std::string& camera, uint64_t seed,
                               sim::DepthFrame* frame_out = nullptr);
Eigen::Vector3d up_in_camera(const sim::Scene& scene, const std::string& camera);

}  // namespace afford::test
