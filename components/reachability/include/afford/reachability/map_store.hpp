#pragma once
// The maps a reachability service holds, and the queries it answers (no DDS: the service process
// converts its messages to and from these types).
#include <memory>
#include <string>
#include <vector>

#include <afford/reachability/query.hpp>

namespace afford::reachability {

struct BatchQuery {
  std::string end_effector;
  std::string kind;  ///< "" : prefer fused-product, then stability, then the first loaded
  std::vector<Eigen::Vector3d> points_S;
  AxisAlignment alignment;
  int best_k = 0;
};

struct BatchResult {
  std::string map_file;
  QualityKind kind = QualityKind::stability;
  std::vector<double> qualities;
  std::vector<PoseCandidate> best;
};

class MapStore {
 public:
  /// Loads every file; throws MapError naming a bad one. With robot_name non-empty, every map must
  /// be of that robot (and URDF hash when given).
  MapStore(const std::vector<std::string>& files, const std::string& robot_name = "",
           uint64_t urdf_hash = 0);
  struct Entry {
    std::string file;
    std::shared_ptr<const ReachabilityMap> map;
  };
  const std::vector<Entry>& maps() const { return maps_; }
  /// The map of an end effector: of `kind` ("stability", "fused-product", ...), or with kind ""
  /// the fused product, else the stability map, else the first loaded. Null when there is none.
  const Entry* find(const std::string& end_effector, const std::string& kind) const;
  /// Throws std::invalid_argument (unknown end effector or kind, bad alignment, too many points).
  BatchResult query(const BatchQuery& q) const;

 private:
  std::vector<Entry> maps_;
};

}  // namespace afford::reachability
