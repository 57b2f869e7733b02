#pragma once
// Conversions between the perception library's types and the IDL messages
// (afford/msg/perception.idl, sensors.idl). Kept apart from the algorithms: only processes and
// tools link afford_perception_msg.
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/msg/perception.h>
#include <afford/msg/sensors.h>
#include <afford/perception/cloud.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::perception {

/// A PointCloud message as a Cloud; throws InputError when its arrays do not match its size.
Cloud from_msg(const msg::PointCloud& m);

/// One primitive of a message; throws InputError for malformed coefficients.
Primitive from_msg(const msg::Primitive& m);
msg::Primitive to_msg(const Primitive& p);

/// The primitives of a Primitives message (what a consumer such as affordance extraction works on).
/// Throws InputError for malformed coefficients.
std::vector<Primitive> from_msg(const msg::Primitives& m);

/// Where the robot and the sensor were when a cloud was taken (S: the robot's stance frame, C: the
/// cloud's frame).
struct RobotPose {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_SC = Eigen::Isometry3d::Identity();
};

/// The Primitives message of one segmented frame (header: the source cloud's; up_S: "up" in the
/// cloud's frame, which the perception library calls S, the sensor's), with the robot's pose at
/// the cloud's stamp where known.
msg::Primitives to_msg(const SegmentationResult& r, const msg::Header& source,
                       const Eigen::Vector3d& up_S, const std::optional<RobotPose>& pose = {});

/// The robot's pose a Primitives message carries (nullopt: none). Throws InputError for a
/// non-finite or non-unit pose.
std::optional<RobotPose> robot_pose_from_msg(const msg::Primitives& m);

}  // namespace afford::perception
