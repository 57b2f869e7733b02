#pragma once
// Generation of extended reachability maps by random sampling of whole-body configurations
// (Sec. 2 of the paper).
//
// Sample i draws every joint uniformly within its limits from a generator seeded by (seed, i), so a
// map depends only on the seed and the number of samples: not on the thread count, the order in
// which threads finish, or how often it was stopped and resumed. Hands: double support, the left
// sole fixed at its stance pose and the right leg closed onto the right sole's stance pose (samples
// it cannot close are dropped). Feet: the other foot stands at its stance pose, the support
// polygon is that sole alone. Self-colliding samples are dropped; a statically unstable one
// (projected CoM outside the polygon) is counted but stores nothing.
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include <afford/reachability/map.hpp>
#include <afford/robot/description.hpp>

namespace afford::reachability {

struct GenerationOptions {
  std::string end_effector = "right_hand";
  QualityKind kind = QualityKind::stability;
  GridSpec grid;
  uint64_t seed = 1;
  int threads = 1;
  uint64_t samples =
      1'000'000;  ///< total samples the map should have (resuming continues up to it)
  /// `samples` for a run that only time ends (max_seconds): 4.6e18, a few 100 000 years of drawing.
  static constexpr uint64_t kUnlimited = uint64_t{1} << 62;
  /// Index of the map's first sample: the map draws samples [first_sample, first_sample +
  /// samples) of the seed. Disjoint parts of one seed (part_options) made by several processes or
  /// machines merge to the map one process makes.
  uint64_t first_sample = 0;
  double max_seconds = 0;  ///< > 0: stop after this long (the map keeps what was drawn)
  /// Distance between the soles' centres in the stance; <= 0: as at the rest posture.
  double stance_width_m = 0;
  std::string left_foot = "left_foot", right_foot = "right_foot";
};

struct Progress {
  uint64_t samples = 0;  ///< drawn, in all (map.header().samples)
  uint64_t target = 0;
  uint64_t dropped = 0;      ///< this run: leg not closable or self-colliding
  uint64_t unstable = 0;     ///< this run: CoM outside the polygon
  uint64_t filled = 0;       ///< cells with a quality > 0
  double elapsed_s = 0;      ///< this run
  double samples_per_s = 0;  ///< this run
};

/// Throws MapError when the map was not made for `model` (its name and URDF hash).
void check_map_robot(const MapHeader& header, const robot::RobotModel& model);

class Generator {
 public:
  /// Throws robot::ModelError (unknown end effector) or std::invalid_argument (bad options).
  Generator(const robot::Robot& robot, GenerationOptions options);

  /// A new, empty map for these options.
  ReachabilityMap make_map() const;
  /// Checks that `map` was made by these options' robot, end effector, kind and grid (to resume).
  void check_resumable(const ReachabilityMap& map) const;

  /// Draws samples map.header().samples .. options.samples into map. `stop` (may be null) ends it
  /// early, after every thread has finished its current batch; on_progress is called about every
  /// progress_period from the calling thread. Returns the final progress.
  Progress run(ReachabilityMap& map, const std::atomic<bool>* stop = nullptr,
               const std::function<void(const Progress&)>& on_progress = {},
               std::chrono::milliseconds progress_period = std::chrono::milliseconds(1000)) const;

  /// The quality of one configuration's sample i, and the cell it goes to (-1: none) — what run()
  /// does per sample, exposed for tests that check stored cells against FK.
  struct Sample {
    bool valid = false;  ///< closed and collision-free
    double quality = 0;
    int64_t cell = -1;
    Eigen::VectorXd q;
    Eigen::Isometry3d X_SE =
        Eigen::Isometry3d::Identity();  ///< the end effector in the stance frame
  };
  Sample sample(uint64_t i) const;

  const GenerationOptions& options() const { return options_; }

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
  GenerationOptions options_;
};

/// Options of a coarse map: 10 cm cells, 3 x 3 directions per cube face x 6 twists (324
/// orientations), x -0.6..1.2, y -1..1, z 0..2 m of the stance frame. Seconds to generate, enough
/// for tests, demos and a first look (production maps: 5 cm, 2700 orientations,
/// docs/reachability.md).
GenerationOptions coarse_options(const std::string& end_effector, uint64_t samples = 1'500'000,
                                 int threads = 2);

/// Part k (0-based) of n of a map of `o.samples` samples: the same options, drawing the k-th of n
/// contiguous, disjoint sample ranges. Throws std::invalid_argument unless 0 <= k < n.
GenerationOptions part_options(GenerationOptions o, uint64_t k, uint64_t n);

/// Generates one map per options and saves each as `prefix + end_effector + ".afrm"`; returns the
/// files.
std::vector<std::string> generate_maps(const robot::Robot& robot,
                                       const std::vector<GenerationOptions>& options,
                                       const std::string& prefix);

}  // namespace afford::reachability
