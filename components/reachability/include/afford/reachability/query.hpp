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

/// The angle step that samples a full circle of orientations finely enough that no orientation cell
/// of the grid is stepped over: half the smallest bin width (radians).
double orientation_step_rad(const GridSpec& spec);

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

/// Sec. 3.3's selection: the k best of the candidates with a quality above 0, spread over the
/// workspace: at most one per position cell of the grid, and every two TCP positions at least
/// min_distance_m apart. Best first; ties: lower `point`, then the earlier candidate.
std::vector<PoseCandidate> select_spread(const Grid& grid, std::vector<PoseCandidate> candidates,
                                         int k, double min_distance_m = 0.0);

/// The candidates of Sec. 3.3 at surface points: each point's best orientation of the set (none
/// where nothing is reached).
std::vector<PoseCandidate> point_candidates(const ReachabilityMap& map,
                                            const std::vector<Eigen::Vector3d>& points_S,
                                            const OrientationSet& set);

/// The candidates of Sec. 3.3 for explicit poses (a cylinder's ring, where every position has its
/// own orientation): each pose with its quality (none where nothing is reached); `point` is the
/// pose's index.
std::vector<PoseCandidate> pose_candidates(const ReachabilityMap& map,
                                           const std::vector<Eigen::Isometry3d>& poses_S);

/// Sec. 3.3: the k best poses over all points and the set's orientations, spread as select_spread
/// does (at most one per position cell, min_distance_m apart), best first.
std::vector<PoseCandidate> best_poses(const ReachabilityMap& map,
                                      const std::vector<Eigen::Vector3d>& points_S,
                                      const OrientationSet& set, int k,
                                      double min_distance_m = 0.0);

}  // namespace afford::reachability
