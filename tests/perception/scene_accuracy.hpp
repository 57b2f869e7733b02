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

/// A planar face of the scene that the view shows by the criteria (the faces check_view checks).
struct VisibleFace {
  std::string name;
  int label = -1;                                        // object * 8 + face, as in DepthFrame
  Eigen::Vector3d n_C = Eigen::Vector3d::Zero();         // its normal in the camera frame
  Eigen::Vector3d centroid_C = Eigen::Vector3d::Zero();  // of its visible pixels
  double visible_length_m = 0;                           // the visible part's long side
  int pixels = 0;
  Eigen::Vector2d image_centre = Eigen::Vector2d::Zero();
};
std::vector<VisibleFace> visible_planar_faces(const sim::Scene& scene, const std::string& camera,
                                              const sim::DepthFrame& frame,
                                              const VisibleSurfaceCriteria& crit = {});

/// A plane as any segmenter reports it, in the camera frame: n . p + d = 0, and its points'
/// centroid.
struct PlaneFit {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};
struct FaceMatch {
  int plane = -1;  // index into the planes; -1: none lies on the face
  bool found = false;
  double normal_deg = 0, offset_m = 0;
};
/// Matches a face by geometry alone (for a segmenter whose pixel labels are not at hand, e.g.
/// CAPE): among the planes whose centroid lies within the face's visible length of its centroid,
/// one within max_normal_deg and max_offset_m (of the face's visible centroid), else the nearest in
/// angle.
FaceMatch match_face(const VisibleFace& face, const std::vector<PlaneFit>& planes,
                     double max_normal_deg = 3.0, double max_offset_m = 0.02);

/// A rendered view as a Cloud, and the scene's up vector in the camera frame.
perception::Cloud render_cloud(const sim::Scene& scene, const std::string& camera, uint64_t seed,
                               sim::DepthFrame* frame_out = nullptr);
Eigen::Vector3d up_in_camera(const sim::Scene& scene, const std::string& camera);

}  // namespace afford::test
