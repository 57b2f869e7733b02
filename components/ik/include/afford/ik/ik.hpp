#pragma once
// Whole-body inverse kinematics with Task Space Regions and static stability (Sec. 4 of the paper),
// solved with Ipopt (interior point; analytic first derivatives, limited-memory quasi-Newton
// Hessian).
//
// The robot stands in double support in the stance frame S (between the soles, x forward, z up, as
// the reachability maps): the left sole is the kinematic root, fixed at (0, w/2, 0); the right sole
// must stay at (0, -w/2, 0) (6 equality constraints) unless a target moves it (a step, Fig. 10),
// when the left sole alone supports the robot. Each target is a TSR (Eq. 7) on one end effector.
// Static stability: the projected CoM inside the feet's support polygon shrunk by a margin (one
// linear inequality per edge, derivatives from the COG Jacobian of Eq. 8). Joint limits are bounds.
// Objective: weighted distance to the rest posture. Solutions in self-collision are refused and the
// next seed is tried.
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/affordances/hypotheses.hpp>
#include <afford/robot/collision.hpp>
#include <afford/robot/description.hpp>

namespace afford::ik {

struct Target {
  std::string end_effector;  ///< e.g. "right_hand"
  affordances::Tsr tsr;      ///< in the stance frame
  std::string name;          ///< for residual reports ("h12 hold right_hand")
  /// End-effector poses X_SE proposed by the reachability maps (Sec. 3.3; a hypothesis's best
  /// poses), best first: each becomes a seed (a damped-least-squares solution towards it).
  std::vector<Eigen::Isometry3d> pose_hints;
};

/// The target that utilises an affordance hypothesis: its end effector and TSR, named
/// "h<id> <affordance> <end effector>", seeded by its best poses from the maps.
Target target_of(const affordances::Hypothesis& h);

struct Request {
  std::vector<Target> targets;
  double stability_margin_m = 0.02;  ///< the support polygon is shrunk by this
  double time_budget_s = 2.0;        ///< over all seeds
  int max_seeds = 12;                ///< DLS, pose hints, rest posture, extra, then random ones
  uint64_t seed = 1;                 ///< random seeds' stream
  std::vector<Eigen::VectorXd>
      extra_seeds;  ///< tried after the rest posture (e.g. from the maps' poses)
  /// Optional (empty or dof values): where the robot is, for a motion that should stay near it
  /// (the next pose of a sequence). The damped-least-squares seed starts here instead of at the
  /// rest posture, and this configuration is the second seed.
  Eigen::VectorXd initial;
};

struct Residual {
  std::string name;  ///< "right_foot position", "h3 support right_hand orientation", "stability
                     ///< margin", ...
  double value = 0;  ///< violation: 0 when satisfied (m or rad)
  double tolerance = 0;
  bool satisfied() const { return value <= tolerance; }
};

struct Result {
  enum class Status { solved, infeasible } status = Status::infeasible;
  Eigen::VectorXd q;                ///< best configuration found (the solution when solved)
  std::vector<Residual> residuals;  ///< of q, checked with FK
  double stability_index = 0;       ///< Eq. 2 at q
  double solve_time_s = 0;
  int seeds_tried = 0;
  std::string solver_status;  ///< Ipopt's status of the last solve
};
const char* to_string(Result::Status s);

struct Options {
  double stance_width_m = 0;  ///< <= 0: as at the rest posture (same as the reachability maps)
  std::string left_foot = "left_foot", right_foot = "right_foot";
  double position_tolerance_m = 1e-3;
  double orientation_tolerance_rad = 1e-2;
  /// Ipopt options set after afford's own ("name=value", e.g. "limited_memory_max_history=12"):
  /// for tuning; an unknown name or bad value makes solve() throw std::invalid_argument.
  std::vector<std::string> ipopt_options;
};

class WholeBodyIk {
 public:
  WholeBodyIk(const robot::Robot& robot, Options options = {});
  ~WholeBodyIk();
  WholeBodyIk(const WholeBodyIk&) = delete;
  WholeBodyIk& operator=(const WholeBodyIk&) = delete;
  /// Never throws for an infeasible request: it comes back as Status::infeasible with the best
  /// residuals found within the time budget. Throws std::invalid_argument for an unknown end
  /// effector or a TSR with rotation bounds other than fixed or free-about-z.
  Result solve(const Request& request) const;
  /// A plain damped-least-squares Jacobian IK (the benchmark's baseline, and the first seed of
  /// solve()): every target's TSR centre pose X_SW * T_we and the right sole (when fixed) as
  /// stacked 6D errors, the CoM's horizontal position pulled back inside the shrunk polygon when it
  /// leaves it, joint limits by clamping, from q when it holds dof values, else from the rest
  /// posture. Returns whether q satisfies every
  /// residual.
  bool damped_least_squares(const Request& request, Eigen::VectorXd& q,
                            int max_iterations = 300) const;
  /// The residuals of a configuration, from FK alone (what a test checks independently).
  std::vector<Residual> residuals(const Eigen::VectorXd& q, const Request& request,
                                  double* stability_index) const;

  const Eigen::Isometry3d& X_S_left_sole() const { return X_SL_; }
  const Eigen::Isometry3d& X_S_right_sole() const { return X_SR_; }

 private:
  const robot::Robot& robot_;
  Options options_;
  robot::SelfCollision collision_;
  Eigen::Isometry3d X_SL_, X_SR_;
  robot::Root root_;
  int right_link_ = -1;
  Eigen::Isometry3d right_X_LE_;
  std::vector<Eigen::Vector3d> contacts_S_, left_contacts_S_;
  bool steps_right_foot(const Request& request) const;

  // Ipopt applications kept between solves (solve() is const and may run on several threads:
  // each call takes a workspace out of the pool and puts it back).
  struct Workspace;
  static constexpr size_t kMaxWorkspaces = 16;
  static constexpr size_t kMaxHintsPerTarget = 3;  // each costs a DLS solve (~0.1 ms)
  std::unique_ptr<Workspace> acquire(bool right_fixed, int rows) const;
  void release(std::unique_ptr<Workspace> ws) const;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<Workspace>> pool_;
};

}  // namespace afford::ik
