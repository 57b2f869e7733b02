#pragma once
// Queries of Sec. 3.2-3.3: the best quality over an orientation set (Eq. 5), over the points of a
// surface (Eq. 6), and the best-k end-effector poses for a surface.
#include <vector>

#include <afford/reachability/map.hpp>

namespace afford::reachability {

/// Table 1's EEF column: one TCP axis (0 = x, 1 = y, 2 = z) along a direction of the stance frame,
/// any rotation about it. Also the sign: +1 aligned, -1 opposite.
struct AxisAlignment {
  int axis = 2;
  Eigen::Vector3d direction_S = Eigen::Vector3d::UnitZ();
};

/// The orientation cells an AxisAlignment touches (Omega of Eq. 5), sampled finely enough that
/// every cell the free rotation passes through is hit.
class OrientationSet {
 public:
  OrientationSet(const Grid& grid, const AxisAlignment& alignment);
  const std::vector<int>& cells() const { return cells_; }
  /// A rotation of the set inside each cell (the one sampled first).
  const std::vector<Eigen::Matrix3d>& rotations() const { return rotations_; }

 private:
  std::vector<int> cells_;
  std::vector<Eigen::Matrix3d> rotations_;
};

/// Eq. 5: max over the set's orientations of the map's quality at position p. `best` (optional)
/// gets the index into set.cells() of the maximum (-1 when nothing is reached).
double best_quality(const ReachabilityMap& map, const Eigen::Vector3d& p_S,
                    const OrientationSet& set, int* best = nullptr);

/// Eq. 5 for every point (the input of Eq. 6's threshold test).
std::vector<double> best_qualities(const ReachabilityMap& map,
                                   const std::vector<Eigen::Vector3d>& points_S,
                                   const OrientationSet& set);

struct PoseCandidate {
  Eigen::Isometry3d X_SE;  ///< at the surface point, with the set's rotation of that cell
  double quality;
  int point;  ///< index of the surface point
};

/// Sec. 3.3: the k best poses over all points and orientations, best first (ties: lower point
/// index).
std::vector<PoseCandidate> best_poses(const ReachabilityMap& map,
                                      const std::vector<Eigen::Vector3d>& points_S,
                                      const OrientationSet& set, int k);

}  // namespace afford::reachability
