#pragma once
// Internal pieces of the segmentation: point moments, plane outlines and the cylinder search.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/perception/outline.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::perception {

/// Sums of points and their outer products: the plane fit of any union of point sets.
struct Moments {
  double n = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  void add(const Eigen::Vector3d& p) {
    n += 1;
    s += p;
    ss.noalias() += p * p.transpose();
  }
  void add(const Moments& o) {
    n += o.n;
    s += o.s;
    ss += o.ss;
  }
  /// The moments of the points of this set that are not in o (a subset of it).
  Moments minus(const Moments& o) const { return {n - o.n, s - o.s, ss - o.ss}; }
  /// The covariance of the points (n > 0).
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d mean = s / n;
    return ss / n - mean * mean.transpose();
  }
};

/// Finds cylinders among the valid pixels that no plane explains (label < 0) or that belong to a
/// tentative plane (a narrow strip, which may be the side of a cylinder seen as locally flat) and
/// appends them to `prims`; their inliers get the new primitive's index in `label`.
void find_cylinders(const Cloud& cloud, const Eigen::Vector3d& up_S,
                    const std::vector<uint8_t>& valid, const std::vector<float>& range,
                    std::vector<int32_t>& label, std::vector<Primitive>& prims,
                    const std::vector<bool>& tentative, const SegmentationParams& P,
                    std::vector<int32_t>& comp_scratch, std::vector<int32_t>& queue_scratch);

}  // namespace afford::perception
