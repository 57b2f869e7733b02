#pragma once
#include <afford/core/params.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::perception {

/// Declares the segmentation parameters (prefix "segmentation.") with their defaults and checks,
/// and returns their values: the same keys for the afford-perception process and `afford perceive`.
SegmentationParams declare_segmentation_params(Parameters& p);

}  // namespace afford::perception
