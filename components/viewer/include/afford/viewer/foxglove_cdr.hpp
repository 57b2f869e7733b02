#pragma once
// The project's messages in Foxglove's own schemas in their OMG IDL form (schema encoding omgidl,
// message encoding cdr: Foxglove recognises them by the names foxglove::PointCloud and
// foxglove::FrameTransforms), for the derived channels that carry bulk data: a cloud as JSON would
// be base64 text ten times the time to make. Written by a small CDR writer of our own (plain CDR,
// little endian): these types are not the project's IDL, so there is no generated code for them.
#include <string>
#include <vector>

#include <afford/msg/perception.h>
#include <afford/msg/robot.h>
#include <afford/msg/sensors.h>
#include <afford/viewer/scenes.hpp>

namespace afford::viewer {

/// foxglove::PointCloud (with what it uses: Time, Pose, PackedElementField).
const FoxgloveSchema& point_cloud_schema();
/// foxglove::FrameTransforms.
const FoxgloveSchema& frame_transforms_schema();

/// The cloud's finite points in its own frame (header.frame_id): fields x, y, z (float32) and, when
/// the cloud has colours, red, green, blue (uint8), 16 bytes a point.
std::string point_cloud_cdr(const msg::PointCloud& cloud);

/// Where a Primitives message's cloud was taken: world -> stance (X_WS) and stance -> the cloud's
/// frame (X_SC), so that Foxglove places the cloud and the /scene channel in the world. Empty
/// (no transforms) when the message has no robot pose.
std::string frame_transforms_cdr(const msg::Primitives& primitives);

/// The robot's stance in the world from its state: world -> stance (X_WS).
std::string frame_transforms_cdr(const msg::RobotState& state);

/// One transform of a FrameTransforms: child's pose X_PC in parent.
struct FrameTransform {
  std::string parent, child;
  msg::Pose X_PC;
};
/// Any transforms at one stamp.
std::string frame_transforms_cdr(const msg::Time& stamp, const std::vector<FrameTransform>& tfs);

}  // namespace afford::viewer
