#pragma once
// Segmentation of a point cloud into environmental primitives: planes (extent, hull, area) and
// cylinders (radius, axis, length), with their orientation relative to gravity (Sec. 3 of the
// paper).
//
// Algorithm (docs/perception.md): on the organized grid, cells of cell_px x cell_px pixels get a
// plane fit from their moments; locally planar cells are grown into regions (normal angle and
// plane distance, both scaled by the depth-dependent sensor noise), regions are refined to pixel
// level and merged, and each is refitted on all its inliers. The pixels no plane explains form
// connected components in which cylinders are found by RANSAC (two-point-and-normals and
// local-axis hypotheses), refined by Gauss-Newton on all their inliers and accepted by radius,
// arc coverage and length. Unorganized clouds are first voxel-filtered, cleaned of outliers and
// projected into a range image from their viewpoint.
//
// Model/data split as in Pinocchio: SegmentationParams is immutable configuration; a Segmenter
// owns its scratch buffers, so use one per thread.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/perception/cloud.hpp>

namespace afford::perception {

struct SegmentationParams {
  // Sensor noise: sigma(r) = noise_sigma_min_m + noise_sigma_per_m r^2 at range r. The default is
  // the Kinect v1 / Xtion model of Khoshelham & Elberink 2012 (1.4 mm at 1 m, 12.8 mm at 3 m), plus
  // a floor for quantisation and calibration error.
  double noise_sigma_per_m = 1.425e-3;
  double noise_sigma_min_m = 0.001;
  double min_range_m = 0.2;  ///< points nearer to the viewpoint are ignored
  double max_range_m = 6.0;  ///< farther points are ignored (Kinect-class depth is unusable beyond)

  // Planes.
  int cell_px = 10;                  ///< cell edge in pixels (64 x 48 cells at 640 x 480)
  double cell_min_valid = 0.5;       ///< fraction of valid pixels a planar cell needs
  double cell_max_rms_sigmas = 2.5;  ///< a cell is planar if its plane-fit RMS <= this * sigma(r)
  double grow_angle_deg =
      15.0;  ///< a cell joins a region if its normal is this close to the region's
  double grow_distance_sigmas =
      3.0;  ///< ... and its centroid this close (in sigma(r)) to the region's plane
  double inlier_sigmas = 2.5;  ///< pixel-level plane membership, in sigma(r)
  double merge_angle_deg =
      15.0;  ///< adjacent regions this parallel whose joint fit is as good are merged
  int min_plane_points = 200;
  double min_plane_area_m2 = 0.01;  ///< smaller planes are dropped (hull area)
  double min_plane_width_m =
      0.04;  ///< planes narrower than this (short side of the extent) are dropped

  // Cylinders.
  bool cylinders = true;
  double min_radius_m = 0.01;
  double max_radius_m = 0.25;
  int min_cylinder_points = 120;  ///< inliers at full resolution
  double min_cylinder_length_m = 0.04;
  double min_arc_deg = 50.0;  ///< the inliers must cover this much of the circumference
  /// The precision/recall trade-off of the cylinders. A cylinder fitted to a box's edge (two faces
  /// and the edge the sensor rounds between them) fits within the noise; it is refused when two
  /// planes, split at some angle around its axis, fit its inliers with an RMS below this times the
  /// cylinder's. Higher refuses more false cylinders (box edges, steps, folds) and loses more real
  /// ones seen over a narrow arc; lower keeps both; 0 turns the check off.
  double min_fold_rms_ratio = 1.0;
  int ransac_iterations = 150;  ///< per cylinder search in one connected component
  int max_cylinders = 30;
  uint64_t seed = 1;  ///< RANSAC stream (results are deterministic for a seed)

  // Orientation classes and unorganized clouds.
  double orientation_tolerance_deg = 10.0;  ///< horizontal / vertical within this
  double voxel_m = 0.01;                    ///< voxel grid of unorganized clouds

  /// Noise standard deviation at range r (m).
  double sigma(double r) const { return noise_sigma_min_m + noise_sigma_per_m * r * r; }
};

enum class PrimitiveType { plane, cylinder };
enum class GravityRelation { horizontal_up, horizontal_down, vertical, inclined };
const char* to_string(PrimitiveType t);
const char* to_string(GravityRelation g);

struct Primitive {
  int id = 0;
  PrimitiveType type = PrimitiveType::plane;
  /// Local frame P in the sensor frame S. Plane: origin at the centre of the extent box, z = normal
  /// (toward the sensor), x = long side. Cylinder: origin at the middle of the axis segment the
  /// inliers cover, z = axis (up; a horizontal axis points right as seen from the sensor), x toward
  /// the sensor.
  Eigen::Isometry3d X_SP = Eigen::Isometry3d::Identity();
  // Plane: n . p + offset = 0, n the unit normal toward the sensor.
  Eigen::Vector3d normal_S = Eigen::Vector3d::Zero();
  double offset_m = 0.0;
  Eigen::Vector2d extent_m =
      Eigen::Vector2d::Zero();          ///< plane: long, short side of the extent box
  std::vector<Eigen::Vector2d> hull_P;  ///< plane: convex hull in P's xy, counter-clockwise
  double area_m2 = 0.0;                 ///< plane: hull area; cylinder: 2 pi r length
  // Cylinder.
  Eigen::Vector3d axis_point_S = Eigen::Vector3d::Zero();  ///< = X_SP origin
  Eigen::Vector3d axis_S = Eigen::Vector3d::Zero();        ///< unit, = X_SP z
  double radius_m = 0.0;
  double length_m = 0.0;
  double arc_deg = 0.0;  ///< part of the circumference the inliers cover
  // Both.
  Eigen::Vector3d centroid_S = Eigen::Vector3d::Zero();  ///< mean of the inliers
  int inliers = 0;
  double rms_m = 0.0;
  GravityRelation gravity = GravityRelation::inclined;
  double angle_to_up_deg = 0.0;
};

/// Wall time of the stages of one segmentation (ms).
struct SegmentationTiming {
  double prepare = 0, cells = 0, grow = 0, refine = 0, hulls = 0, cylinders = 0, total = 0;
};

struct SegmentationResult {
  std::vector<Primitive> primitives;  ///< planes first (largest first), then cylinders
  int input_points = 0;
  /// Input points the segmentation used (finite, not (0, 0, 0), within the range limits); for an
  /// unorganized cloud at most those of its range image's pixels that hold one.
  int valid_points = 0;
  /// Per point of the segmented (organized) cloud: index into primitives, or -1.
  std::vector<int32_t> labels;
  uint32_t width = 0,
           height =
               0;  ///< of the grid that labels refers to (the range image for unorganized input)
  SegmentationTiming timing;
};

class Segmenter {
 public:
  explicit Segmenter(const SegmentationParams& params = {});
  ~Segmenter();
  Segmenter(Segmenter&&) noexcept;
  Segmenter& operator=(Segmenter&&) noexcept;

  /// Segments a cloud. up_S is "up" (-gravity) in the cloud's frame, any length > 0. Throws
  /// InputError for an empty or all-invalid cloud, a zero or non-finite up vector.
  SegmentationResult segment(const Cloud& cloud, const Eigen::Vector3d& up_S);

  const SegmentationParams& params() const { return params_; }

 private:
  struct Scratch;
  SegmentationParams params_;
  std::unique_ptr<Scratch> scratch_;
};

/// An unorganized cloud as a range image seen from its viewpoint (after a voxel grid of voxel_m and
/// statistical outlier removal), so that the organized pipeline applies. Throws InputError when no
/// valid point remains.
Cloud organize(const Cloud& unorganized, double voxel_m);

/// Classifies a direction relative to up (both unit): planes by their normal, cylinders by their
/// axis.
GravityRelation classify_plane(const Eigen::Vector3d& normal, const Eigen::Vector3d& up,
                               double tol_deg, double* angle_deg);
GravityRelation classify_axis(const Eigen::Vector3d& axis, const Eigen::Vector3d& up,
                              double tol_deg, double* angle_deg);

}  // namespace afford::perception
