#pragma once
// A simulated RGB-D (depth) camera: pinhole projection, ray casting against a Scene, and a noise
// model of structured-light sensors such as the Kinect v1 and Asus Xtion.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/sim/raycast.hpp>
#include <afford/sim/scene.hpp>

namespace afford::sim {

/// Pinhole intrinsics in pixels. Defaults: the Kinect v1 / Xtion depth camera at 640x480 (the
/// nominal 525 px focal length of ROS's openni calibration, principal point at the image centre).
struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
};

/// Depth noise and missing returns. The axial noise sigma(z) = sigma_min + k z^2 follows
/// Khoshelham & Elberink 2012 (Kinect v1: k = 1.425e-3 per metre, i.e. 1.4 mm at 1 m, 12.8 mm at 3
/// m).
struct DepthNoise {
  bool enabled = true;
  double sigma_per_m = 1.425e-3;  ///< k in sigma = sigma_min + k z^2 (1/m)
  double sigma_min_m = 0.0;       ///< noise floor (m)
  double min_range_m = 0.5;       ///< nearer surfaces give no return (Kinect: ~0.5 m)
  double max_range_m = 5.0;       ///< farther surfaces give no return
  double max_incidence_deg =
      80.0;                ///< steeper incidence (angle between ray and normal) gives no return
  double dropout = 0.005;  ///< probability of a missing return anywhere (speckle, IR absorption)
  /// Standard deviation of the depth noise at depth z (m).
  double sigma(double z_m) const { return sigma_min_m + sigma_per_m * z_m * z_m; }
};

/// Pixels and area of one face seen in a frame (from the noise-free geometry).
struct FaceVisibility {
  int object = -1;
  int face = -1;
  int pixels = 0;
  double area_m2 = 0.0;  ///< sum of the pixels' footprints on the surface
};

struct DepthFrame {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_C;  ///< row-major, camera optical frame (m); NaN: no return
  std::vector<int32_t> label;  ///< object * 8 + face of each pixel, -1: nothing or no return
  std::vector<FaceVisibility> visible;  ///< faces with at least one valid pixel
  const FaceVisibility* visibility(int object, int face) const;
};

class Camera {
 public:
  explicit Camera(const Intrinsics& k = {}, const DepthNoise& noise = {});
  /// Renders the scene seen from X_WC. Deterministic for a given seed (the noise of pixel i is
  /// drawn from its own stream).
  DepthFrame render(const RayCaster& scene, const Eigen::Isometry3d& X_WC, uint64_t seed) const;
  const Intrinsics& intrinsics() const { return k_; }
  const DepthNoise& noise() const { return noise_; }

 private:
  Intrinsics k_;
  DepthNoise noise_;
};

}  // namespace afford::sim
