#pragma once
// A simulated camera view as perception's input: the rendered depth frame as a Cloud, and the
// up direction in the camera frame from the scene's gravity. Target afford_perception_sim (the
// CLI, benchmarks and tests that render scenes; perception itself knows nothing of the simulator).
#include <string>

#include <Eigen/Geometry>

#include <afford/perception/cloud.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/scene.hpp>

namespace afford::perception {

inline Cloud to_cloud(const sim::DepthFrame& f, std::string frame_id = "camera_optical") {
  Cloud c;
  c.width = static_cast<uint32_t>(f.width);
  c.height = static_cast<uint32_t>(f.height);
  c.points_S = f.points_C;
  c.frame_id = std::move(frame_id);
  return c;
}

/// Unit up vector (against gravity) in the frame of a camera at X_WC.
inline Eigen::Vector3d up_in_camera(const sim::Scene& scene, const Eigen::Isometry3d& X_WC) {
  return -(X_WC.linear().transpose() * scene.gravity_W).normalized();
}

}  // namespace afford::perception
