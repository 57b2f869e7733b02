#pragma once
// The affordance memory (in the spirit of ArmarX's ArMem; Kaiser et al., IJHR 2015, Fig. 11: what
// the robot believes between perceiving and acting). It keeps the primitives and the hypotheses of
// every frame in the world frame W across frames and views:
// - a new primitive is associated with a stored one of the same type whose normal (plane) or axis
//   (cylinder) agrees and whose extent overlaps, and fused with it (merged outline, parameters
//   averaged over the last views, observation count, first and last seen);
// - ids stay stable across frames (a hypothesis is the same while its primitive, affordance and end
//   effector are);
// - an entry is forgotten only after it was in view (the camera's frustum, facing it, nothing of
//   the frame in front of it) and not seen in several frames: what is out of view is kept;
// - verification results (Sec. 5) are attached to the hypotheses by id; a rejected hypothesis is
//   not proposed again, and a re-perception of the same surface keeps its state.
// No DDS here: afford-memory (memory_main.cpp) wires it to the topics.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/affordances/hypotheses.hpp>
#include <afford/perception/segmentation.hpp>

namespace afford::memory {

/// The depth camera's image, to tell whether a stored surface was in view. The defaults are the
/// simulated camera's (afford-sim-camera: 640 x 480, ROS's nominal 525 px focal length) and the
/// perception's range limits (SegmentationParams: 0.2 to 6 m).
struct ViewModel {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;
  double min_range_m = 0.2, max_range_m = 6.0;
  /// A plane seen more obliquely than this (between its normal and the line of sight) is not
  /// expected to be segmented: not in view for forgetting.
  double max_incidence_deg = 75.0;
};

struct MemoryOptions {
  double normal_tolerance_deg = 10.0;  ///< normals (planes) or axes (cylinders) agree within
  double plane_distance_m = 0.03;      ///< a plane's centroid this near the stored plane
  double overlap_gap_m = 0.05;         ///< outlines (axis segments) this near count as overlapping
  double axis_distance_m = 0.05;       ///< cylinders: axes this near each other
  double radius_tolerance_m = 0.02;    ///< cylinders: radii within
  /// Parameters are averaged over at most this many views (a running mean that keeps following
  /// later, maybe better views instead of freezing).
  int fusion_window = 20;
  int forget_after_misses = 3;  ///< frames in view without being seen before it is forgotten
  ViewModel view;
};

enum class Verification { unverified, verified, rejected };
const char* to_string(Verification v);
/// Throws std::invalid_argument naming the text for anything but the three names.
Verification verification_from_string(const std::string& s);

/// A force-based verification of a hypothesis (afford-verify's VerificationResult).
struct VerificationRecord {
  uint32_t hypothesis_id = 0;
  Verification decision = Verification::unverified;  ///< unverified: the try was aborted
  std::string reason;
  double peak_force_n = 0.0, displacement_m = 0.0;
  double stamp_s = 0.0;                        ///< when the result came (s since the epoch)
  std::optional<Eigen::Vector3d> p_W_contact;  ///< where the hand touched (nullopt: no contact)
};

struct PrimitiveEntry {
  uint32_t id = 0;
  /// Fused, in the world frame: its X_SP is X_WP, normal_S is the normal in W, and so on.
  perception::Primitive p_W;
  int observations = 0;
  int misses = 0;  ///< frames in a row it was in view and not seen
  double first_seen_s = 0.0, last_seen_s = 0.0;
};

struct HypothesisEntry {
  uint32_t id = 0;
  uint32_t primitive_id = 0;  ///< PrimitiveEntry::id
  /// As last observed, in the stance frame S of that observation (X_WS); its id and primitive are
  /// the memory's.
  affordances::Hypothesis h_S;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  int observations = 0;
  double first_seen_s = 0.0, last_seen_s = 0.0;
  Verification state = Verification::unverified;
  int tries = 0;                           ///< verification results received
  std::optional<VerificationRecord> last;  ///< the last of them
};

/// One perceived frame: its primitives (in the cloud's frame C) and, where afford-affordances made
/// them, its hypotheses (in the stance frame S, ids those of this frame).
struct Frame {
  double stamp_s = 0.0;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_SC = Eigen::Isometry3d::Identity();
  std::vector<perception::Primitive> primitives_C;
  std::vector<affordances::Hypothesis> hypotheses_S;
};

struct UpdateReport {
  int fused = 0, added = 0, forgotten = 0, hypotheses_added = 0;
  int merged = 0;                         ///< stored entries folded into another (merge_matching)
  std::map<int, uint32_t> primitive_ids;  ///< the frame's Primitive::id -> PrimitiveEntry::id
};

/// What a query selects; an empty field selects anything.
struct Query {
  std::string affordance, end_effector;
  std::optional<bool> reachable;
  std::optional<Verification> state;
};

class AffordanceMemory {
 public:
  /// Half the side of a verified hypothesis' region around its contact (m): a palm's width on
  /// either side of where it pushed.
  static constexpr double kVerifiedRadiusM = 0.1;

  /// Throws std::invalid_argument for a non-positive tolerance or window.
  explicit AffordanceMemory(MemoryOptions options = {});

  /// Associates, fuses and forgets with one frame. Throws std::invalid_argument (naming the
  /// problem) for a non-finite pose or primitive, or a hypothesis of a primitive the frame lacks;
  /// the memory is then unchanged.
  UpdateReport update(const Frame& frame);

  /// Attaches a verification result to its hypothesis; false (nothing changes) for an unknown id.
  bool apply(const VerificationRecord& result);

  const std::vector<PrimitiveEntry>& primitives() const { return primitives_; }
  const std::vector<HypothesisEntry>& hypotheses() const { return hypotheses_; }
  const HypothesisEntry* hypothesis(uint32_t id) const;
  const PrimitiveEntry* primitive(uint32_t id) const;
  std::vector<const HypothesisEntry*> query(const Query& q) const;

  /// The hypotheses to propose, expressed in the stance frame X_WS_now (ids the memory's): all but
  /// the rejected ones. A verified one's region is narrowed to kVerifiedRadiusM around where the
  /// hand touched: what touch showed to hold is the surface there (a wing may be rigid, a cabinet
  /// door holds at its hinge side).
  std::vector<affordances::Hypothesis> proposals(const Eigen::Isometry3d& X_WS_now) const;

  uint64_t updates() const { return updates_; }
  const MemoryOptions& options() const { return options_; }

 private:
  std::optional<size_t> associate(const perception::Primitive& p_W) const;
  void fuse(PrimitiveEntry& e, const perception::Primitive& p_W, double stamp_s) const;
  void forget_unseen(const Frame& f, const std::vector<bool>& seen, UpdateReport& r);
  void update_hypotheses(const Frame& f, UpdateReport& r);
  /// Entries that fusion has made match each other (a rail first seen in two pieces, then whole)
  /// become one: the older keeps its id and takes the other's surface and hypotheses.
  void merge_matching(std::vector<bool>& seen, UpdateReport& r);
  /// Entry j folded into entry i (i older): surfaces fused by their observations, hypotheses
  /// moved, a decided verification state kept over an undecided one.
  void merge_into(size_t i, size_t j, UpdateReport& r);

  MemoryOptions options_;
  std::vector<PrimitiveEntry> primitives_;
  std::vector<HypothesisEntry> hypotheses_;
  uint32_t next_primitive_id_ = 1, next_hypothesis_id_ = 1;
  uint64_t updates_ = 0;
};

/// Whether a stored primitive (in W) was in view of a camera at X_WC (optical frame: z forward, x
/// right, y down): every hull vertex (plane) or axis end (cylinder) in the image and the range, the
/// plane facing the camera within max_incidence_deg, and none of the frame's planes (occluders_W)
/// in front of any of those points.
bool in_view(const perception::Primitive& p_W, const Eigen::Isometry3d& X_WC, const ViewModel& v,
             const std::vector<perception::Primitive>& occluders_W);

}  // namespace afford::memory
