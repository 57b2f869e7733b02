#pragma once
// A reachability map as the page draws it on demand: the best quality over all orientations of
// each reached position cell, at the cell's centre in the stance frame, coloured as the slices
// are (blue low - green - yellow - red 1).
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <afford/reachability/map.hpp>
#include <afford/viewer/ws_server.hpp>

namespace afford::viewer {

/// {"file", "end_effector", "kind", "frame": "stance", "cell_m", "points": [x, y, z, ...] (m),
/// "quality": [...], "rgb": [r, g, b, ...] (0..255)}, only the reached cells.
std::string reachability_points_json(const reachability::ReachabilityMap& map,
                                     const std::string& file);

/// The maps the page may ask for: those the viewer's `maps` parameter names and those announced
/// on afford/reachability/maps; no other file is read. Thread-safe.
class ReachabilityPages {
 public:
  explicit ReachabilityPages(const std::vector<std::string>& files);
  void announced(const std::string& file);
  /// "/reachability/maps.json": [{"file", "end_effector", "kind"}]; "/reachability/points.json"
  /// with query file=PATH (percent-encoded): reachability_points_json. nullopt for other paths.
  /// Throws std::invalid_argument for a file not on offer, or one that does not load.
  std::optional<Page> page(const std::string& path, const std::string& query);

 private:
  const std::string& points_of(const std::string& file);  // mutex_ held; cached
  std::mutex mutex_;
  std::set<std::string> files_;
  std::map<std::string, std::string> points_;                        // file -> JSON
  std::map<std::string, std::pair<std::string, std::string>> what_;  // file -> eef, kind
};
}  // namespace afford::viewer
