#include <afford/sim/camera.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include <afford/core/random.hpp>

namespace afford::sim {

namespace {
constexpr int kFacesPerObject = 8;  // label = object * 8 + face (a box has 6 faces)
}

const FaceVisibility* DepthFrame::visibility(int object, int face) const {
  for (const auto& v : visible) {
    if (v.object == object && v.face == face) return &v;
  }
  return nullptr;
}

Camera::Camera(const Intrinsics& k, const DepthNoise& noise) : k_(k), noise_(noise) {
  if (k.width <= 0 || k.height <= 0 || !(k.fx > 0) || !(k.fy > 0)) {
    throw std::invalid_argument("camera intrinsics: width, height, fx and fy must be > 0");
  }
  if (!(noise.min_range_m >= 0) || !(noise.max_range_m > noise.min_range_m)) {
    throw std::invalid_argument("camera noise: need 0 <= min_range_m < max_range_m");
  }
}

DepthFrame Camera::render(const RayCaster& scene, const Eigen::Isometry3d& X_WC,
                          uint64_t seed) const {
  DepthFrame f;
  f.width = k_.width;
  f.height = k_.height;
  const size_t n = static_cast<size_t>(k_.width) * k_.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.points_C.assign(n, Eigen::Vector3f(nan, nan, nan));
  f.label.assign(n, -1);
  const Eigen::Matrix3d R_WC = X_WC.linear();
  const Eigen::Vector3d o_W = X_WC.translation();
  const double cos_max = std::cos(noise_.max_incidence_deg * std::numbers::pi / 180.0);
  std::map<int, FaceVisibility> vis;
  for (int v = 0; v < k_.height; ++v) {
    for (int u = 0; u < k_.width; ++u) {
      const size_t i = static_cast<size_t>(v) * k_.width + u;
      // d_C has z = 1, so the ray parameter t of a hit is its depth.
      const Eigen::Vector3d d_C((u - k_.cx) / k_.fx, (v - k_.cy) / k_.fy, 1.0);
      Hit hit;
      if (!scene.cast(o_W, R_WC * d_C, noise_.max_range_m * 2.0, &hit)) continue;
      const double z = hit.t;
      const double cos_inc = std::abs(hit.n_W.dot(R_WC * d_C.normalized()));
      if (noise_.enabled) {
        if (z < noise_.min_range_m || z > noise_.max_range_m || cos_inc < cos_max) continue;
      }
      auto rng = SplitMix64::for_item(seed, i);
      if (noise_.enabled && rng.uniform() < noise_.dropout) continue;
      const int label = hit.object * kFacesPerObject + hit.face;
      f.label[i] = label;
      auto& fv = vis[label];
      fv.object = hit.object;
      fv.face = hit.face;
      ++fv.pixels;
      // Footprint of one pixel on the surface: solid angle cos^3(a)/(fx fy) (a: off-axis angle,
      // cos a = 1/|d_C|) times range^2 = z^2 |d_C|^2, over cos(incidence).
      const double dn = d_C.norm();
      fv.area_m2 += (z / k_.fx) * (z / k_.fy) / dn / std::max(cos_inc, 1e-3);
      const double z_noisy = noise_.enabled ? z + noise_.sigma(z) * rng.normal() : z;
      f.points_C[i] = (d_C * z_noisy).cast<float>();
    }
  }
  for (const auto& kv : vis) f.visible.push_back(kv.second);
  return f;
}

}  // namespace afford::sim
