#include <afford/reachability/map_store.hpp>

#include <fmt/format.h>

namespace afford::reachability {
namespace {
// A bound on one request's work: a million surface points is ~20 ms of Eq. 5.
constexpr std::size_t kMaxPoints = 1'000'000;
constexpr int kMaxBestK = 10'000;
}  // namespace

MapStore::MapStore(const std::vector<std::string>& files, const std::string& robot, uint64_t hash) {
  for (const auto& f : files) {
    auto m = std::make_shared<const ReachabilityMap>(ReachabilityMap::load(f));
    if (!robot.empty() &&
        (m->header().robot_name != robot || (hash != 0 && m->header().urdf_hash != hash))) {
      throw MapError(
          fmt::format("{}: a map of robot '{}', not of '{}'", f, m->header().robot_name, robot));
    }
    for (const auto& e : maps_) {
      if (e.map->header().end_effector == m->header().end_effector &&
          e.map->header().kind == m->header().kind) {
        throw MapError(fmt::format("{} and {}: two {} maps of '{}'", e.file, f,
                                   to_string(m->header().kind), m->header().end_effector));
      }
    }
    maps_.push_back({f, std::move(m)});
  }
}

const MapStore::Entry* MapStore::find(const std::string& end_effector,
                                      const std::string& kind) const {
  const Entry* chosen = nullptr;
  const auto rank = [](QualityKind k) {
    return k == QualityKind::fused_product ? 0 : k == QualityKind::stability ? 1 : 2;
  };
  for (const auto& e : maps_) {
    const auto& h = e.map->header();
    if (h.end_effector != end_effector) continue;
    if (!kind.empty()) {
      if (kind == to_string(h.kind)) chosen = &e;
    } else if (!chosen || rank(h.kind) < rank(chosen->map->header().kind)) {
      chosen = &e;
    }
  }
  return chosen;
}

BatchResult MapStore::query(const BatchQuery& q) const {
  const Entry* chosen = find(q.end_effector, q.kind);
  if (!chosen) {
    std::vector<std::string> have;
    for (const auto& e : maps_)
      have.push_back(
          fmt::format("{}/{}", e.map->header().end_effector, to_string(e.map->header().kind)));
    throw std::invalid_argument(fmt::format(
        "no {}map of end effector '{}' (loaded: {})", q.kind.empty() ? "" : q.kind + " ",
        q.end_effector, have.empty() ? "none" : fmt::format("{}", fmt::join(have, ", "))));
  }
  if (q.points_S.size() > kMaxPoints) {
    throw std::invalid_argument(
        fmt::format("{} points exceed the limit of {} per request", q.points_S.size(), kMaxPoints));
  }
  if (q.best_k < 0 || q.best_k > kMaxBestK)
    throw std::invalid_argument(fmt::format("best_k must be in 0..{}", kMaxBestK));
  for (const auto& p : q.points_S) {
    if (!p.allFinite()) throw std::invalid_argument("a surface point is not finite");
  }
  const auto& map = *chosen->map;
  const OrientationSet set(map.grid(), q.alignment);  // throws on a bad axis or direction
  BatchResult r;
  r.map_file = chosen->file;
  r.kind = map.header().kind;
  r.qualities = best_qualities(map, q.points_S, set);
  if (q.best_k > 0) r.best = best_poses(map, q.points_S, set, q.best_k);
  return r;
}

}  // namespace afford::reachability
