#pragma once
// The 6D grid of an extended reachability map (Sec. 2 of the paper) over end-effector poses X_SE in
// the stance frame S (between the soles, on the ground, x forward, z up).
//
// Position: a box with cubic cells. Orientation: the direction of the TCP's z axis binned on an
// equi-angular cube map (6 faces x n x n cells, each at most 90/n degrees wide), times the twist
// about that axis in m bins. Why not roll/pitch/yaw: RPY cells shrink to slivers near pitch +-90
// degrees (gimbal lock), so one bin spans very different rotations there; the cube map's cells are
// within a factor of about 1.4 of each other in area, and "the z axis along a direction" (Table
// 1's support rule) is then a single direction cell, every twist.
#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afford::reachability {

struct GridSpec {
  // Default bounds: where the bundled robot's hands reach stably in double support (measured: a
  // coarse 30 s map spans x -1.15..1.25, y -1.25..0.95 for the right hand, z up to 2.15), both
  // hands, above the ground.
  Eigen::Vector3d min_m{-1.2, -1.3, 0.0};  ///< position bounds in the stance frame, metres
  Eigen::Vector3d max_m{1.3, 1.3, 2.2};
  double cell_m = 0.05;  ///< position cell edge
  int dir_per_face = 5;  ///< cube-map cells per face edge (90/5 = 18 degrees)
  int twist_bins = 18;   ///< bins of the twist about the TCP z axis (20 degrees)

  /// Throws std::invalid_argument on non-finite, empty or oversized grids.
  void validate() const;
  bool operator==(const GridSpec& o) const;
};

/// Index arithmetic of a grid. Cell index = ((ix * ny + iy) * nz + iz) * n_orient + io.
class Grid {
 public:
  explicit Grid(const GridSpec& spec);
  const GridSpec& spec() const { return spec_; }
  std::array<int, 3> position_dims() const { return {nx_, ny_, nz_}; }
  int orientation_cells() const { return n_orient_; }
  uint64_t size() const { return size_; }

  /// Index of the position cell of p, or -1 outside the bounds.
  int64_t position_index(const Eigen::Vector3d& p_SE) const;
  /// Index of the orientation cell of R (TCP axes in the stance frame).
  int orientation_index(const Eigen::Matrix3d& R_SE) const;
  /// Cell of a pose, or -1 outside the bounds.
  int64_t index(const Eigen::Isometry3d& X_SE) const {
    const int64_t p = position_index(X_SE.translation());
    return p < 0 ? -1 : p * n_orient_ + orientation_index(X_SE.linear());
  }
  /// The pose at the centre of a cell.
  Eigen::Isometry3d cell_center(uint64_t index) const;
  Eigen::Vector3d position_center(int64_t position_index) const;
  Eigen::Matrix3d orientation_center(int orientation_index) const;

 private:
  GridSpec spec_;
  int nx_, ny_, nz_, n_orient_;
  uint64_t size_;
};

}  // namespace afford::reachability
