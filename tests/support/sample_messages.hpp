#pragma once
// Sample messages the tests send and expect back (topic pub/echo, the viewer's Foxglove channels,
// recordings). tests/viewer/foxglove_client_test.sh reads kPrimitives from this file by its first
// and last lines: keep them as they are.

namespace afford::testing {

// Every member of Primitives (and of Primitive, Header, Pose, ...) set away from its default.
const char* const kPrimitives = R"({
  "header": {"stamp": {"sec": 1766300000, "nanosec": 123456789}, "frame_id": "camera_optical",
             "seq": 42},
  "up": {"x": 0.0, "y": -0.8660254, "z": -0.5},
  "input_points": 307200, "valid_points": 280001, "processing_ms": 31.25,
  "primitives": [
    {"id": 3, "type": "PRIMITIVE_PLANE",
     "pose": {"position": {"x": 0.1, "y": -0.2, "z": 1.5},
              "orientation": {"x": 0.0, "y": 0.7071068, "z": 0.0, "w": 0.7071068}},
     "coefficients": [0.0, -0.8660254, -0.5, 1.25],
     "extent": {"x": 1.2, "y": 0.8, "z": 0.0},
     "hull": [{"x": -0.6, "y": -0.4}, {"x": 0.6, "y": -0.4}, {"x": 0.6, "y": 0.4}],
     "area": 0.96, "radius": 0.0, "length": 0.0, "inlier_count": 51234, "rms_error": 0.004,
     "gravity_relation": "GRAVITY_HORIZONTAL_UP", "angle_to_up_deg": 2.5},
    {"id": 7, "type": "PRIMITIVE_CYLINDER",
     "pose": {"position": {"x": -0.3, "y": 0.1, "z": 2.0},
              "orientation": {"x": 0.5, "y": 0.5, "z": 0.5, "w": 0.5}},
     "coefficients": [-0.3, 0.1, 2.0, 0.0, 0.0, 1.0, 0.02],
     "extent": {"x": 0.04, "y": 0.04, "z": 1.1}, "hull": [],
     "area": 0.138, "radius": 0.02, "length": 1.1, "inlier_count": 812, "rms_error": 0.0015,
     "gravity_relation": "GRAVITY_INCLINED", "angle_to_up_deg": 38.0}],
  "has_robot_pose": true,
  "X_WS": {"position": {"x": 0.9, "y": 0.0, "z": 0.0},
           "orientation": {"x": 0.0, "y": 0.0, "z": 0.3826834, "w": 0.9238795}},
  "X_SC": {"position": {"x": 0.05, "y": 0.0, "z": 1.6},
           "orientation": {"x": -0.5, "y": 0.5, "z": -0.5, "w": 0.5}}
})";

}  // namespace afford::testing
