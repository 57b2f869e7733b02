#include <afford/reachability/query.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace afford::reachability {

double orientation_step_rad(const GridSpec& s) {
  return 0.5 * std::min(M_PI / 2 / s.dir_per_face, 2 * M_PI / s.twist_bins);
}

OrientationSet::OrientationSet(const Grid& grid, const AxisAlignment& a) {
  if (a.axis < 0 || a.axis > 2)
    throw std::invalid_argument("AxisAlignment: axis must be 0 (x), 1 (y) or 2 (z)");
  const double norm = a.direction_S.norm();
  if (!(norm > 1e-9) || !a.direction_S.allFinite())
    throw std::invalid_argument("AxisAlignment: direction must be non-zero and finite");
  const Eigen::Vector3d n = a.direction_S / norm;
  // A rotation taking the TCP axis onto n, then the free rotation about n.
  const Eigen::Matrix3d R0 =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::Unit(a.axis), n).toRotationMatrix();
  const double step = orientation_step_rad(grid.spec());
  const int count = static_cast<int>(std::ceil(2 * M_PI / step));
  for (int i = 0; i < count; ++i) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(2 * M_PI * i / count, n).toRotationMatrix() * R0;
    const int c = grid.orientation_index(R);
    if (std::find(cells_.begin(), cells_.end(), c) == cells_.end()) {
      cells_.push_back(c);
      rotations_.push_back(R);
    }
  }
}

double best_quality(const ReachabilityMap& map, const Eigen::Vector3d& p, const OrientationSet& set,
                    int* best) {
  if (best) *best = -1;
  const int64_t pi = map.grid().position_index(p);
  if (pi < 0) return 0.0;
  const uint8_t* base =
      map.cells().data() +
      static_cast<std::size_t>(pi) * static_cast<std::size_t>(map.grid().orientation_cells());
  uint8_t v = 0;
  const auto& cells = set.cells();
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const uint8_t c = base[cells[k]];
    if (c > v) {
      v = c;
      if (best) *best = static_cast<int>(k);
    }
  }
  return ReachabilityMap::dequantize(v);
}

std::vector<double> best_qualities(const ReachabilityMap& map,
                                   const std::vector<Eigen::Vector3d>& points,
                                   const OrientationSet& set) {
  std::vector<double> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(best_quality(map, p, set));
  return out;
}

std::vector<PoseCandidate> select_spread(const Grid& grid, std::vector<PoseCandidate> candidates,
                                         int k, double min_distance_m) {
  std::erase_if(candidates, [](const PoseCandidate& c) { return !(c.quality > 0); });
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const PoseCandidate& a, const PoseCandidate& b) {
                     return a.quality > b.quality || (a.quality == b.quality && a.point < b.point);
                   });
  std::vector<PoseCandidate> out;
  std::vector<int64_t> cells;
  const double d2 = min_distance_m * min_distance_m;
  for (const auto& c : candidates) {
    if (static_cast<int>(out.size()) >= k) break;
    const int64_t cell = grid.position_index(c.X_SE.translation());
    if (cell < 0 || std::find(cells.begin(), cells.end(), cell) != cells.end()) continue;
    const bool near = std::any_of(out.begin(), out.end(), [&](const PoseCandidate& o) {
      return (o.X_SE.translation() - c.X_SE.translation()).squaredNorm() < d2;
    });
    if (near) continue;
    cells.push_back(cell);
    out.push_back(c);
  }
  return out;
}

std::vector<PoseCandidate> point_candidates(const ReachabilityMap& map,
                                            const std::vector<Eigen::Vector3d>& points,
                                            const OrientationSet& set) {
  std::vector<PoseCandidate> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    int best = -1;
    const double q = best_quality(map, points[i], set, &best);
    if (best < 0) continue;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = set.rotations()[static_cast<std::size_t>(best)];
    X.translation() = points[i];
    out.push_back({X, q, static_cast<int>(i)});
  }
  return out;
}

std::vector<PoseCandidate> pose_candidates(const ReachabilityMap& map,
                                           const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<PoseCandidate> out;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double q = map.quality(poses[i]);
    if (q > 0) out.push_back({poses[i], q, static_cast<int>(i)});
  }
  return out;
}

std::vector<PoseCandidate> best_poses(const ReachabilityMap& map,
                                      const std::vector<Eigen::Vector3d>& points,
                                      const OrientationSet& set, int k, double min_distance_m) {
  return select_spread(map.grid(), point_candidates(map, points, set), k, min_distance_m);
}

}  // namespace afford::reachability
