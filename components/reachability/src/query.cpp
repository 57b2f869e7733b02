#include <afford/reachability/query.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace afford::reachability {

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
  // Half the smallest bin width: the sampled circle cannot step over a cell.
  const auto& s = grid.spec();
  const double step = 0.5 * std::min(M_PI / 2 / s.dir_per_face, 2 * M_PI / s.twist_bins);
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

std::vector<PoseCandidate> best_poses(const ReachabilityMap& map,
                                      const std::vector<Eigen::Vector3d>& points,
                                      const OrientationSet& set, int k) {
  std::vector<PoseCandidate> all;
  const int n_orient = map.grid().orientation_cells();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int64_t pi = map.grid().position_index(points[i]);
    if (pi < 0) continue;
    const uint8_t* base =
        map.cells().data() + static_cast<std::size_t>(pi) * static_cast<std::size_t>(n_orient);
    for (std::size_t c = 0; c < set.cells().size(); ++c) {
      const uint8_t v = base[set.cells()[c]];
      if (v == 0) continue;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = set.rotations()[c];
      X.translation() = points[i];
      all.push_back({X, ReachabilityMap::dequantize(v), static_cast<int>(i)});
    }
  }
  const auto better = [](const PoseCandidate& a, const PoseCandidate& b) {
    return a.quality > b.quality || (a.quality == b.quality && a.point < b.point);
  };
  const std::size_t kk = std::min(all.size(), static_cast<std::size_t>(std::max(k, 0)));
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(kk), all.end(), better);
  all.resize(kk);
  return all;
}

}  // namespace afford::reachability
