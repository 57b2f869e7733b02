#pragma once
// Internal pieces of the segmentation: plane outlines and the cylinder search.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/perception/outline.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::perception {

/// Finds cylinders among the valid pixels that no plane explains (label < 0) or that belong to a
/// tentative plane (a narrow strip, which may be the side of a cylinder seen as locally flat) and
/// appends them to `prims`; their inliers get the new primitive's index in `label`.
void find_cylinders(const Cloud& cloud, const Eigen::Vector3d& up_S,
                    const std::vector<uint8_t>& valid, const std::vector<float>& range,
                    std::vector<int32_t>& label, std::vector<Primitive>& prims,
                    const std::vector<bool>& tentative, const SegmentationParams& P,
                    std::vector<int32_t>& comp_scratch, std::vector<int32_t>& queue_scratch);

}  // namespace afford::perception
