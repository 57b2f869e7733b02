#pragma once
// Point clouds as the perception library sees them: no DDS, no PCL types in the interface.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace afford::perception {

/// Bad input (unreadable or malformed file, empty or all-invalid cloud, zero gravity, ...).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Points in the sensor frame S (metres), row-major when organized (height > 1). Invalid points are
/// NaN; loaders turn the (0, 0, 0) that some drivers write for "no return" into NaN.
struct Cloud {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<Eigen::Vector3f> points_S;
  std::string frame_id;
  /// The sensor's origin in S (PCD VIEWPOINT); normals are oriented toward it.
  Eigen::Vector3f viewpoint_S = Eigen::Vector3f::Zero();

  bool organized() const { return height > 1; }
  size_t size() const { return points_S.size(); }
};

/// True for a finite point that is not the (0, 0, 0) "no return" marker.
inline bool valid(const Eigen::Vector3f& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
         (p.x() != 0.0f || p.y() != 0.0f || p.z() != 0.0f);
}

}  // namespace afford::perception
