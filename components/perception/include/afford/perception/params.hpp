#pragma once
#include <functional>

#include <afford/core/params.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::perception {

/// A new set of segmentation parameters, after one of them changed at run time.
using SegmentationChange = std::function<void(const SegmentationParams&)>;

/// Declares the segmentation parameters (prefix "segmentation.") with their defaults and checks,
/// and returns their values: the same keys for the afford-perception process and `afford perceive`.
/// With on_change they are runtime parameters: each change is checked against the others (a
/// maximum above its minimum) and passed on as the whole new set.
SegmentationParams declare_segmentation_params(Parameters& p, SegmentationChange on_change = {});

}  // namespace afford::perception
