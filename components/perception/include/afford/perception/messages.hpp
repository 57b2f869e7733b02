#pragma once
// Conversions between the perception library's types and the IDL messages
// (afford/msg/perception.idl, sensors.idl). Kept apart from the algorithms: only processes and
// tools link afford_perception_msg.
#include <Eigen/Core>

#include <afford/msg/perception.h>
#include <afford/msg/sensors.h>
#include <afford/perception/cloud.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::perception {

/// A PointCloud message as a Cloud; throws InputError when its arrays do not match its size.
Cloud from_msg(const msg::PointCloud& m);

/// The primitives of a Primitives message (what a consumer such as affordance extraction works on).
/// Throws InputError for malformed coefficients.
std::vector<Primitive> from_msg(const msg::Primitives& m);

/// The Primitives message of one segmented frame (header: the source cloud's).
msg::Primitives to_msg(const SegmentationResult& r, const msg::Header& source,
                       const Eigen::Vector3d& up_S);

}  // namespace afford::perception
