#include <afford/perception/params.hpp>

namespace afford::perception {

SegmentationParams declare_segmentation_params(Parameters& p) {
  SegmentationParams s;
  const auto d = [&](const char* key, double& v, const char* help, double lo, double hi) {
    v = p.declare<double>(std::string("segmentation.") + key, v, help, {.min = lo, .max = hi});
  };
  const auto i = [&](const char* key, int& v, const char* help, int lo, int hi) {
    v = p.declare<int>(std::string("segmentation.") + key, v, help, {.min = lo, .max = hi});
  };
  d("noise_sigma_per_m", s.noise_sigma_per_m, "depth noise k in sigma = sigma_min + k r^2 (1/m)", 0,
    1);
  d("noise_sigma_min_m", s.noise_sigma_min_m, "depth noise floor (m)", 0, 0.1);
  d("min_range_m", s.min_range_m, "ignore nearer points (m)", 0, 100);
  d("max_range_m", s.max_range_m, "ignore farther points (m)", 0.01, 1000);
  i("cell_px", s.cell_px, "cell edge for the plane search (pixels)", 2, 64);
  d("grow_angle_deg", s.grow_angle_deg, "region growing: max normal angle (deg)", 0.1, 60);
  d("inlier_sigmas", s.inlier_sigmas, "plane inlier distance in noise sigmas", 0.5, 20);
  d("merge_angle_deg", s.merge_angle_deg, "merge adjacent planes this parallel (deg)", 0, 45);
  i("min_plane_points", s.min_plane_points, "smallest plane (points)", 3, 10000000);
  d("min_plane_area_m2", s.min_plane_area_m2, "smallest plane (hull area, m^2)", 0, 1000);
  d("min_plane_width_m", s.min_plane_width_m, "narrowest plane (short side of its extent, m)", 0,
    100);
  s.cylinders = p.declare<bool>("segmentation.cylinders", s.cylinders, "search cylinders");
  d("min_radius_m", s.min_radius_m, "smallest cylinder radius (m)", 0.001, 10);
  d("max_radius_m", s.max_radius_m, "largest cylinder radius (m)", 0.002, 10);
  i("min_cylinder_points", s.min_cylinder_points, "smallest cylinder (inliers)", 10, 10000000);
  d("min_arc_deg", s.min_arc_deg, "inliers must cover this much of the circumference (deg)", 0,
    360);
  i("ransac_iterations", s.ransac_iterations, "cylinder hypotheses per search", 1, 100000);
  i("max_cylinders", s.max_cylinders, "most cylinders per frame", 0, 10000);
  d("orientation_tolerance_deg", s.orientation_tolerance_deg, "horizontal/vertical within (deg)", 0,
    45);
  d("voxel_m", s.voxel_m, "voxel grid for unorganized clouds (m)", 0, 1);
  s.seed =
      static_cast<uint64_t>(p.declare<int64_t>("segmentation.seed", 1, "RANSAC seed", {.min = 0}));
  if (s.max_radius_m <= s.min_radius_m)
    throw ParameterError("segmentation.max_radius_m must exceed min_radius_m");
  if (s.max_range_m <= s.min_range_m)
    throw ParameterError("segmentation.max_range_m must exceed min_range_m");
  return s;
}

}  // namespace afford::perception
