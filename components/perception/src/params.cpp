#include <afford/perception/params.hpp>

#include <memory>

namespace afford::perception {

namespace {

// The checks between parameters, at start and after each change.
void check_together(const SegmentationParams& s) {
  if (s.max_radius_m <= s.min_radius_m)
    throw ParameterError("segmentation.max_radius_m must exceed min_radius_m");
  if (s.max_range_m <= s.min_range_m)
    throw ParameterError("segmentation.max_range_m must exceed min_range_m");
}

// Declares the parameters into one SegmentationParams: fixed, or runtime with on_change.
class Declarer {
 public:
  Declarer(Parameters& p, SegmentationChange on_change)
      : p_(p), on_change_(std::move(on_change)), current_(std::make_shared<SegmentationParams>()) {}

  template <class T, class Field>
  void add(const char* key, Field SegmentationParams::*field, const char* help,
           const ParamCheck<T>& check = {}) {
    const std::string name = std::string("segmentation.") + key;
    const T start = static_cast<T>(current_.get()->*field);
    const T value = on_change_ ? p_.declare_runtime<T>(name, start, help, check, change<T>(field))
                               : p_.declare<T>(name, start, help, check);
    current_.get()->*field = static_cast<Field>(value);
  }
  SegmentationParams result() const { return *current_; }

 private:
  // Checks the whole set with the new value and hands it on; the set is kept only then.
  template <class T, class Field>
  std::function<void(const T&)> change(Field SegmentationParams::*field) {
    return [current = current_, on_change = on_change_, field](const T& v) {
      SegmentationParams next = *current;
      next.*field = static_cast<Field>(v);
      check_together(next);
      on_change(next);
      *current = next;
    };
  }
  Parameters& p_;
  SegmentationChange on_change_;
  std::shared_ptr<SegmentationParams> current_;  // changes come one at a time (parameter service)
};

}  // namespace

SegmentationParams declare_segmentation_params(Parameters& p, SegmentationChange on_change) {
  Declarer d(p, std::move(on_change));
  const auto real = [&](const char* key, double SegmentationParams::*f, const char* help, double lo,
                        double hi) { d.add<double>(key, f, help, {.min = lo, .max = hi}); };
  const auto count = [&](const char* key, int SegmentationParams::*f, const char* help, int lo,
                         int hi) { d.add<int>(key, f, help, {.min = lo, .max = hi}); };
  using S = SegmentationParams;
  real("noise_sigma_per_m", &S::noise_sigma_per_m,
       "depth noise k in sigma = sigma_min + k r^2 (1/m)", 0, 1);
  real("noise_sigma_min_m", &S::noise_sigma_min_m, "depth noise floor (m)", 0, 0.1);
  real("min_range_m", &S::min_range_m, "ignore nearer points (m)", 0, 100);
  real("max_range_m", &S::max_range_m, "ignore farther points (m)", 0.01, 1000);
  count("cell_px", &S::cell_px, "cell edge for the plane search (pixels)", 2, 64);
  real("grow_angle_deg", &S::grow_angle_deg, "region growing: max normal angle (deg)", 0.1, 60);
  real("inlier_sigmas", &S::inlier_sigmas, "plane inlier distance in noise sigmas", 0.5, 20);
  real("merge_angle_deg", &S::merge_angle_deg, "merge adjacent planes this parallel (deg)", 0, 45);
  count("min_plane_points", &S::min_plane_points, "smallest plane (points)", 3, 10000000);
  real("min_plane_area_m2", &S::min_plane_area_m2, "smallest plane (hull area, m^2)", 0, 1000);
  real("min_plane_width_m", &S::min_plane_width_m, "narrowest plane (short side of its extent, m)",
       0, 100);
  d.add<bool>("cylinders", &S::cylinders, "search cylinders");
  real("min_radius_m", &S::min_radius_m, "smallest cylinder radius (m)", 0.001, 10);
  real("max_radius_m", &S::max_radius_m, "largest cylinder radius (m)", 0.002, 10);
  count("min_cylinder_points", &S::min_cylinder_points, "smallest cylinder (inliers)", 10,
        10000000);
  real("min_arc_deg", &S::min_arc_deg, "inliers must cover this much of the circumference (deg)", 0,
       360);
  real("min_fold_rms_ratio", &S::min_fold_rms_ratio,
       "a cylinder is refused when two planes fit its inliers below this times its RMS: higher = "
       "fewer false cylinders, more missed",
       0, 10);
  count("ransac_iterations", &S::ransac_iterations, "cylinder hypotheses per search", 1, 100000);
  count("max_cylinders", &S::max_cylinders, "most cylinders per frame", 0, 10000);
  real("orientation_tolerance_deg", &S::orientation_tolerance_deg,
       "horizontal/vertical within (deg)", 0, 45);
  real("voxel_m", &S::voxel_m, "voxel grid for unorganized clouds (m)", 0, 1);
  d.add<int64_t>("seed", &S::seed, "RANSAC seed", {.min = 0});
  const SegmentationParams s = d.result();
  check_together(s);
  return s;
}

}  // namespace afford::perception
