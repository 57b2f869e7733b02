#pragma once
// An extended reachability map R_e (Eq. 1): for every cell of the grid, the best quality in [0, 1]
// of the whole-body configurations seen whose end effector e lies in that cell.
//
// Storage in memory: one byte per cell, dense (quality q stored as ceil(255 q), 0 = never reached
// with a quality above 0). Dense because the queries of Eq. 5/6 are random look-ups that must cost
// a few nanoseconds (a hash or block map costs a multiple), merging is a byte-wise max, and a
// 40-million-cell map is 40 MB. On disk the payload is zstd-compressed: unreached cells dominate.
#include <cstdint>
#include <string>
#include <vector>

#include <afford/reachability/grid.hpp>

namespace afford::reachability {

enum class QualityKind : uint8_t {
  stability = 0,       ///< Eq. 2
  manipulability = 1,  ///< extended manipulability (ref. 19)
  fused_product = 2,   ///< Eq. 3
  fused_weighted = 3,  ///< weighted linear combination
  fused_min = 4,
};
const char* to_string(QualityKind k);
QualityKind quality_kind_from_string(const std::string& s);  ///< throws std::invalid_argument

/// A map file that cannot be used: the message names the file and the problem.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sample indices [first, end) of one seed.
struct SampleRange {
  uint64_t first = 0, end = 0;
  bool operator==(const SampleRange&) const = default;
};

/// The union of two range lists (each sorted and disjoint); throws MapError naming the first
/// overlap.
std::vector<SampleRange> join_ranges(const std::vector<SampleRange>& a,
                                     const std::vector<SampleRange>& b);

struct MapHeader {
  std::string robot_name;
  uint64_t urdf_hash = 0;        ///< RobotModel::urdf_hash of the robot it was made for
  std::string end_effector;      ///< e.g. "right_hand"
  std::string frame = "stance";  ///< the frame the poses are in
  double stance_width_m = 0.2;   ///< distance between the soles' centres in the stance
  QualityKind kind = QualityKind::stability;
  GridSpec grid;
  uint64_t seed = 0;     ///< generation seed (0: a merge of several seeds)
  uint64_t samples = 0;  ///< samples drawn so far, in all (resuming continues from here)
  /// First sample index of a generated map: maps of one seed split across processes or machines
  /// draw disjoint index ranges (GenerationOptions::first_sample), and merge to the map one process
  /// would have made.
  uint64_t sample_offset = 0;
  /// The sample indices of `seed` this map holds, [first, end), sorted, disjoint and not adjacent
  /// (empty for a merge of several seeds): what merge() checks to never count a sample twice.
  std::vector<SampleRange> ranges;
  std::string note;  ///< free text: how it was made
};

class ReachabilityMap {
 public:
  ReachabilityMap(MapHeader header);

  const MapHeader& header() const { return header_; }
  MapHeader& header() { return header_; }
  const Grid& grid() const { return grid_; }
  const std::vector<uint8_t>& cells() const { return cells_; }
  std::vector<uint8_t>& cells() { return cells_; }

  static uint8_t quantize(double q);  ///< [0,1] -> 0..255 with any q > 0 at least 1
  static double dequantize(uint8_t v) { return v / 255.0; }

  /// Quality at a pose (0 outside the bounds or unreached).
  double quality(const Eigen::Isometry3d& X_SE) const {
    const int64_t i = grid_.index(X_SE);
    return i < 0 ? 0.0 : dequantize(cells_[static_cast<std::size_t>(i)]);
  }
  /// Raises a cell to q if q is higher (Eq. 1's max). Thread-safe (atomic per byte).
  void raise(uint64_t index, uint8_t q);

  uint64_t filled() const;                               ///< cells with a quality above 0
  std::vector<uint64_t> histogram(int bins = 10) const;  ///< of filled cells' qualities

  /// Cell-wise maximum (associative, commutative). Throws MapError if the maps do not match, or if
  /// both hold a sample of the same seed (overlapping ranges: it would be counted twice).
  void merge(const ReachabilityMap& other);
  void check_compatible(const ReachabilityMap& other, const std::string& what) const;

  /// Writes the versioned file (header, zstd payload, checksum); atomic (files::write_atomically:
  /// never over a device, FIFO or link; throws files::FileError naming the file).
  void save(const std::string& path) const;
  /// Reads a file; throws MapError on a missing, truncated, corrupted or foreign file.
  static ReachabilityMap load(const std::string& path);
  /// The same from a file's bytes (`name` for the messages; the fuzz target's entry).
  static ReachabilityMap from_bytes(const std::vector<uint8_t>& file, const std::string& name);
  /// The checksum that ends a map file (FNV-1a, 64 bit, over every byte before it).
  static uint64_t checksum(const uint8_t* data, std::size_t bytes);

 private:
  MapHeader header_;
  Grid grid_;
  std::vector<uint8_t> cells_;
};

/// Fusion of maps of one robot, end effector and grid (Eq. 3 and alternatives).
ReachabilityMap fuse_product(const std::vector<const ReachabilityMap*>& maps);
ReachabilityMap fuse_weighted(const std::vector<const ReachabilityMap*>& maps,
                              const std::vector<double>& weights);
ReachabilityMap fuse_min(const std::vector<const ReachabilityMap*>& maps);

}  // namespace afford::reachability
