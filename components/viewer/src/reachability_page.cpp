#include <afford/viewer/reachability_page.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include <afford/reachability/slice.hpp>

namespace afford::viewer {

std::string reachability_points_json(const reachability::ReachabilityMap& map,
                                     const std::string& file) {
  const auto& grid = map.grid();
  const auto& cells = map.cells();
  const auto n_orient = static_cast<uint64_t>(grid.orientation_cells());
  std::vector<double> points, quality;
  std::vector<int> rgb;
  for (uint64_t p = 0; p * n_orient < grid.size(); ++p) {
    // Cells are position-major: a position's orientations are one block (Grid::index).
    const auto first = cells.begin() + static_cast<std::ptrdiff_t>(p * n_orient);
    const uint8_t best = *std::max_element(first, first + static_cast<std::ptrdiff_t>(n_orient));
    if (best == 0) continue;
    const Eigen::Vector3d c = grid.position_center(static_cast<int64_t>(p));
    points.insert(points.end(), {c.x(), c.y(), c.z()});
    const double q = reachability::ReachabilityMap::dequantize(best);
    quality.push_back(q);
    uint8_t colour[3];
    reachability::quality_color(q, colour);
    rgb.insert(rgb.end(), {colour[0], colour[1], colour[2]});
  }
  const auto& h = map.header();
  return nlohmann::ordered_json{{"file", file},
                                {"end_effector", h.end_effector},
                                {"kind", reachability::to_string(h.kind)},
                                {"frame", "stance"},
                                {"cell_m", grid.spec().cell_m},
                                {"points", points},
                                {"quality", quality},
                                {"rgb", rgb}}
      .dump();
}

namespace {

// The value of `key` in a query string, percent-decoded ("" when absent).
std::string query_value(const std::string& query, const std::string& key) {
  for (std::size_t at = 0; at <= query.size();) {
    const auto end = std::min(query.find('&', at), query.size());
    const std::string pair = query.substr(at, end - at);
    if (pair.rfind(key + "=", 0) == 0) {
      std::string v;
      for (std::size_t i = key.size() + 1; i < pair.size(); ++i) {
        if (pair[i] == '%') {
          if (i + 2 >= pair.size() || !std::isxdigit(static_cast<unsigned char>(pair[i + 1])) ||
              !std::isxdigit(static_cast<unsigned char>(pair[i + 2])))
            throw std::invalid_argument("a malformed %-escape in " + key);
          v.push_back(static_cast<char>(std::stoi(pair.substr(i + 1, 2), nullptr, 16)));
          i += 2;
        } else {
          v.push_back(pair[i] == '+' ? ' ' : pair[i]);
        }
      }
      return v;
    }
    at = end + 1;
  }
  return "";
}

}  // namespace

ReachabilityPages::ReachabilityPages(const std::vector<std::string>& files)
    : files_(files.begin(), files.end()) {}

void ReachabilityPages::announced(const std::string& file) {
  std::lock_guard lock(mutex_);
  files_.insert(file);
}

const std::string& ReachabilityPages::points_of(const std::string& file) {
  if (const auto it = points_.find(file); it != points_.end()) return it->second;
  try {
    const auto map = reachability::ReachabilityMap::load(file);
    what_[file] = {map.header().end_effector, reachability::to_string(map.header().kind)};
    return points_[file] = reachability_points_json(map, file);
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
}

std::optional<Page> ReachabilityPages::page(const std::string& path, const std::string& query) {
  std::lock_guard lock(mutex_);
  if (path == "/reachability/maps.json") {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& f : files_) {
      try {
        points_of(f);
        list.push_back({{"file", f}, {"end_effector", what_[f].first}, {"kind", what_[f].second}});
      } catch (const std::invalid_argument& e) {
        list.push_back({{"file", f}, {"error", e.what()}});
      }
    }
    return Page{"application/json", list.dump()};
  }
  if (path != "/reachability/points.json") return std::nullopt;
  const std::string file = query_value(query, "file");
  if (!files_.count(file))
    throw std::invalid_argument(
        fmt::format("map '{}' is not on offer (these are: {})", file, fmt::join(files_, ", ")));
  return Page{"application/json", points_of(file)};
}

}  // namespace afford::viewer
