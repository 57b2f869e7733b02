#include <afford/affordances/projection.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include <afford/reachability/query.hpp>
#include <afford/reachability/slice.hpp>

namespace afford::affordances {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// One hypothesis, ready to rate surface points: its region and, for a plane, its orientation set.
struct Rater {
  const Hypothesis* h;
  std::optional<reachability::OrientationSet> set;  // planes
  double yaw0 = 0;  // a ring: the angle about the axis of the TCP at displacement yaw 0
};

// The TCP axis a region aligns with w's z (T_we maps it there).
int aligned_axis(const Tsr& t) {
  Eigen::Index axis = 0;
  t.T_we.linear().row(2).cwiseAbs().maxCoeff(&axis);
  return static_cast<int>(axis);
}

Rater rater(const Hypothesis& h, const reachability::ReachabilityMap& map) {
  Rater r{&h, std::nullopt, 0.0};
  if (!h.outline_W.empty()) {
    r.set.emplace(map.grid(),
                  reachability::AxisAlignment{aligned_axis(h.tsr), h.tsr.X_SW.linear().col(2)});
  } else {
    const Eigen::Vector3d t = h.tsr.T_we.translation();
    r.yaw0 = std::atan2(t.y(), t.x());
  }
  return r;
}

// Eq. 5 at a surface point (stance frame): a plane's orientation set there, or the palm on the
// cylinder's surface at that point.
double rate(const Rater& r, const reachability::ReachabilityMap& map, const Eigen::Vector3d& p_S) {
  if (r.set) return reachability::best_quality(map, p_S, *r.set);
  const Tsr& t = r.h->tsr;
  const Eigen::Vector3d w = t.X_SW.inverse() * p_S;
  const double z = std::clamp(w.z(), t.bounds(2, 0), t.bounds(2, 1));
  const double yaw = std::atan2(w.y(), w.x()) - r.yaw0;
  return map.quality(t.X_SW * Eigen::Translation3d(0, 0, z) *
                     Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * t.T_we);
}

}  // namespace

QualityImage project_quality(const perception::Cloud& cloud,
                             const perception::SegmentationResult& seg,
                             const std::vector<Hypothesis>& hypotheses,
                             const reachability::ReachabilityMap& map,
                             const std::string& end_effector, const Eigen::Isometry3d& X_SC) {
  if (!cloud.organized() || seg.labels.size() != cloud.size())
    throw std::invalid_argument(fmt::format(
        "a projection needs an organized cloud (a depth image) whose labels are its pixels: {} x "
        "{} points, {} labels",
        cloud.width, cloud.height, seg.labels.size()));
  std::vector<std::vector<Rater>> by_label(seg.primitives.size());
  for (const auto& h : hypotheses) {
    if (h.end_effector != end_effector) continue;
    for (std::size_t l = 0; l < seg.primitives.size(); ++l)
      if (seg.primitives[l].id == h.primitive) by_label[l].push_back(rater(h, map));
  }
  QualityImage img;
  img.width = cloud.width;
  img.height = cloud.height;
  img.quality.assign(cloud.size(), kNan);
  img.range_m.assign(cloud.size(), kNan);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points_S[i];
    if (!perception::valid(p)) continue;
    img.range_m[i] = (p - cloud.viewpoint_S).norm();
    img.quality[i] = -1.0f;
    const int l = seg.labels[i];
    if (l < 0 || static_cast<std::size_t>(l) >= by_label.size() || by_label[l].empty()) continue;
    const Eigen::Vector3d p_S = X_SC * p.cast<double>();
    double q = 0;
    for (const auto& r : by_label[static_cast<std::size_t>(l)]) q = std::max(q, rate(r, map, p_S));
    img.quality[i] = static_cast<float>(q);
  }
  // The best poses: at the pixel of a rated point nearest to each.
  for (const auto& h : hypotheses) {
    if (h.end_effector != end_effector) continue;
    for (const auto& b : h.best) {
      const Eigen::Vector3d p_C = X_SC.inverse() * b.X_SE.translation();
      double best = std::numeric_limits<double>::infinity();
      uint32_t at = 0;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!(img.quality[i] >= 0)) continue;
        const double d = (cloud.points_S[i].cast<double>() - p_C).squaredNorm();
        if (d < best) {
          best = d;
          at = static_cast<uint32_t>(i);
        }
      }
      if (std::isfinite(best)) img.best_pixels.push_back(at);
    }
  }
  return img;
}

std::vector<uint8_t> render(const QualityImage& img, bool normalize) {
  float top = 0;
  for (float q : img.quality)
    if (q > top) top = q;
  const float scale = normalize && top > 0 ? 1.0f / top : 1.0f;
  float far = 0;
  for (float r : img.range_m)
    if (r > far) far = r;
  std::vector<uint8_t> rgb(img.quality.size() * 3, 0);
  for (std::size_t i = 0; i < img.quality.size(); ++i) {
    uint8_t* px = rgb.data() + 3 * i;
    const float q = img.quality[i];
    if (q > 0) {
      reachability::quality_color(std::min(1.0f, q * scale), px);
    } else if (q == 0 || q == -1.0f) {
      // Unreached points of rated primitives light grey; other surfaces darker, nearer brighter.
      const auto g = static_cast<uint8_t>(q == 0 ? 210 : 40 + 90 * (1 - img.range_m[i] / far));
      px[0] = px[1] = px[2] = g;
    }
  }
  // White crosses of 7 px on the best poses.
  const int w = static_cast<int>(img.width), h = static_cast<int>(img.height);
  for (uint32_t b : img.best_pixels) {
    const int x0 = static_cast<int>(b) % w, y0 = static_cast<int>(b) / w;
    for (int d = -3; d <= 3; ++d) {
      for (const auto& [x, y] : {std::pair{x0 + d, y0}, std::pair{x0, y0 + d}}) {
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        std::fill_n(rgb.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * w + x), 3, uint8_t{255});
      }
    }
  }
  return rgb;
}

}  // namespace afford::affordances
