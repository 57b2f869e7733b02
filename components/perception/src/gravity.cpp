// Gravity from the scene's support surfaces (gravity.hpp).
#include <afford/perception/gravity.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace afford::perception {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// A support surface is a sizeable part of the view: a family with fewer of the valid points is a
// patch of something else (a scan whose frame is not an upright camera's finds only such patches).
constexpr double kMinSupportShare = 0.05;

// The planes of the cloud, segmented with the upright prior (it only sets their gravity classes,
// which the estimate does not use); no cylinders.
SegmentationResult planes_of(const Cloud& cloud, SegmentationParams params,
                             const Eigen::Vector3d& prior_up) {
  params.cylinders = false;
  return Segmenter(params).segment(cloud, prior_up);
}

// Planes whose normal (toward the sensor) lies within kMaxCameraTiltDeg of the prior.
std::vector<const Primitive*> support_candidates(const std::vector<Primitive>& planes,
                                                 const Eigen::Vector3d& prior_up) {
  std::vector<const Primitive*> out;
  for (const auto& p : planes) {
    if (p.type == PrimitiveType::plane &&
        p.normal_S.dot(prior_up) >= std::cos(kMaxCameraTiltDeg * kDeg))
      out.push_back(&p);
  }
  return out;
}

// The candidates parallel to `seed` (within angle_deg): its family.
UpEstimate family_of(const Primitive& seed, const std::vector<const Primitive*>& candidates,
                     double angle_deg) {
  UpEstimate e;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Primitive* p : candidates) {
    if (p->normal_S.dot(seed.normal_S) < std::cos(angle_deg * kDeg)) continue;
    sum += p->inliers * p->normal_S;
    e.area_m2 += p->area_m2;
    e.inliers += p->inliers;
    ++e.planes;
  }
  e.up_S = sum.normalized();
  e.from_scene = true;
  return e;
}

}  // namespace

UpEstimate estimate_up(const Cloud& cloud, const SegmentationParams& params) {
  const Eigen::Vector3d prior_up(0, -1, 0);  // the optical frame of an upright camera: y down
  const SegmentationResult seg = planes_of(cloud, params, prior_up);
  const auto candidates = support_candidates(seg.primitives, prior_up);
  UpEstimate best;
  for (const Primitive* seed : candidates) {
    const UpEstimate e = family_of(*seed, candidates, params.grow_angle_deg);
    if (e.area_m2 > best.area_m2) best = e;
  }
  if (best.inliers < kMinSupportShare * seg.valid_points) best = UpEstimate{};
  best.tilt_deg = std::acos(std::clamp(best.up_S.dot(prior_up), -1.0, 1.0)) / kDeg;
  return best;
}

}  // namespace afford::perception
