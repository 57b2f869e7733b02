#pragma once
// Affordance hypotheses (Sec. 3.1-3.3): the set H of every (primitive, affordance, end effector) a
// rule allows (Eq. 4), their stability over the primitive's surface (Eq. 5), the reachable subset
// H_R (Eq. 6), the best end-effector poses (Sec. 3.3) and the Task Space Region of each (Eq. 7).
//
// The reachability maps are used in-process (a MapStore), not through the afford-reachability
// service: a frame needs Eq. 5 at thousands of surface points for dozens of hypotheses within the
// 20 ms budget, and the maps are read-only, so every consumer can map them itself.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/affordances/rules.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/reachability/map_store.hpp>
#include <afford/robot/description.hpp>

namespace afford::affordances {

/// A Task Space Region (Berenson et al., ref. 25; Eq. 7). With X_SW the region's frame w (the
/// primitive's local frame) in the stance frame and T_we the end-effector offset, a TCP pose
/// X_SE = X_SW * X(d) * T_we is in the region for every displacement d = (x, y, z, roll, pitch,
/// yaw) within bounds (row i: min, max; metres, radians; X(d) = translation * Rz(yaw) Ry(pitch)
/// Rx(roll)).
struct Tsr {
  Eigen::Isometry3d X_SW = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_we = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 2> bounds = Eigen::Matrix<double, 6, 2>::Zero();
};

struct Hypothesis {
  int id = 0;
  int primitive = 0;  ///< Primitive::id
  std::string affordance;
  std::string end_effector;
  std::string rule;             ///< the rule's source (file:line)
  int surface_points = 0;       ///< points sampled on the primitive's surface
  double best_stability = 0.0;  ///< max of Eq. 5 over the surface (0 without a stability map)
  bool reachable = false;       ///< Eq. 6: best_stability > sigma
  std::string maps;             ///< what answered: "stability + fused-product", or why nothing did
  /// Sec. 3.3, X_SE in the stance frame, best first: those of the best_k poses of this primitive
  /// and end effector (over all its hypotheses, spread) that lie in this hypothesis's region.
  std::vector<reachability::PoseCandidate> best;
  Tsr tsr;
  /// Planes: the primitive's convex hull in the xy plane of the TSR frame W (m, counter-clockwise),
  /// the perceived surface inside the extent box of tsr.bounds. Cylinders: empty.
  std::vector<Eigen::Vector2d> outline_W;
  /// What touch said (afford-memory: "unverified", "verified", "rejected"); empty: not known
  /// (afford-affordances' own, made from one frame).
  std::string verification;
};

struct HypothesisOptions {
  double surface_resolution_m = 0.05;  ///< spacing of the surface samples of Eq. 5
  double sigma = 0.2;                  ///< Eq. 6 threshold on stability
  int best_k = 6;  ///< Sec. 3.3: poses per primitive and end effector (Fig. 8: the six best)
  /// Sec. 3.3: the poses of one primitive and end effector at least this far apart (TCP
  /// positions), besides never two in one position cell of the map.
  double min_pose_distance_m = 0.05;
  int max_points_per_primitive = 4000;  ///< bigger surfaces are sampled coarser (floors)
};

/// Moves hypothesis h's region onto a refined estimate p_S of its primitive (in the stance frame S;
/// afford-memory's, fused across views): the region's frame, a plane's extent and outline, a
/// cylinder's length and a wrapping hand's radius. The rule's TCP offset, free rotations and the
/// axis' direction (a cylinder's region may be the flipped one) stay as they were.
void refit_region(Hypothesis& h, const perception::Primitive& p_S);

/// Whether a pose X_SE lies in a region (within the tolerances on the displacement d).
bool in_region(const Tsr& tsr, const Eigen::Isometry3d& X_SE, double tol_m = 1e-6,
               double tol_rad = 1e-6);

class HypothesisGenerator {
 public:
  /// maps may be null (H only, nothing reachable).
  HypothesisGenerator(RuleSet rules, const robot::RobotDescription& robot,
                      std::shared_ptr<const reachability::MapStore> maps,
                      HypothesisOptions options = {});

  /// H with reachability for the primitives of one frame. X_SC: the camera (primitives' frame) in
  /// the stance frame.
  std::vector<Hypothesis> generate(const std::vector<perception::Primitive>& primitives,
                                   const Eigen::Isometry3d& X_SC) const;

  const RuleSet& rules() const { return rules_; }

 private:
  RuleSet rules_;
  std::vector<std::pair<std::string, std::string>> eefs_;  ///< name, kind
  std::shared_ptr<const reachability::MapStore> maps_;
  HypothesisOptions options_;
};

/// The surface points of a primitive (in its own frame S) at a spacing: planes inside their hull,
/// cylinders along their axis (for rules whose TCP axis is the cylinder's: a hand that wraps around
/// it is sampled on the ring at the radius instead, where its TCP goes).
std::vector<Eigen::Vector3d> surface_points(const perception::Primitive& p, double spacing_m,
                                            int max_points);

}  // namespace afford::affordances
