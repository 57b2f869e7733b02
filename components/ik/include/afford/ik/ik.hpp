#pragma once
// Whole-body inverse kinematics with Task Space Regions and static stability (Sec. 4 of the paper),
// solved with Ipopt (interior point; analytic first derivatives, limited-memory quasi-Newton
// Hessian).
//
// The robot stands in double support in the stance frame S (between the soles, x forward, z up, as
// the reachability maps): the left sole is the kinematic root, fixed at (0, w/2, 0); the right sole
// must stay at (0, -w/2, 0) (6 equality constraints) unless a target moves it (a step, Fig. 10),
// when the left sole alone supports the robot; a target on the left foot makes the right sole the
// root and the sole support instead (either foot may step, not both). Each target is a TSR (Eq. 7)
// on one end effector. Static stability: the projected CoM inside the feet's support polygon shrunk
// by a margin (one linear inequality per edge, derivatives from the COG Jacobian of Eq. 8). Joint
// limits are bounds. Objective: weighted distance to the rest posture. Solutions in self-collision
// are refused and the next seed is tried.
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/affordances/hypotheses.hpp>
#include <afford/ik/scene.hpp>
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
  /// A contact on a plane (support, lean): the surface's outline in the region frame's xy (m,
  /// convex, counter-clockwise). With it, every contact point of the end effector (the sole's or
  /// palm's corners of the description) must lie inside the outline, at least
  /// Request::contact_margin_m from its edges: the whole sole on the tread, not only its centre.
  std::vector<Eigen::Vector2d> outline_W;
  int primitive = -1;  ///< the primitive it touches (Primitive::id), -1: none
};

/// The target that utilises an affordance hypothesis: its end effector and TSR, named
/// "h<id> <affordance> <end effector>", seeded by its best poses from the maps; a plane's outline
/// for the contact points, except for a grasp (a hand closes on a face smaller than its palm).
Target target_of(const affordances::Hypothesis& h);

struct Request {
  std::vector<Target> targets;
  double stability_margin_m = 0.02;  ///< the support polygon is shrunk by this
  /// Contact points at least this far inside a target's outline (issue 17: 1 cm; the bundled
  /// robot's 0.24 m sole on a 0.28 m going leaves 2 cm each way at most).
  double contact_margin_m = 0.01;
  double time_budget_s = 2.0;  ///< over all seeds, on Options::budget_clock
  int max_seeds = 12;          ///< DLS, pose hints, rest posture, extra, then random ones
  uint64_t seed = 1;           ///< random seeds' stream
  std::vector<Eigen::VectorXd>
      extra_seeds;  ///< tried after the rest posture (e.g. from the maps' poses)
  /// The scene (issue 17; obstacles_of() makes it from the perceived primitives): a solution whose
  /// links reach into an obstacle deeper than collision_tolerance_m is refused like one in
  /// self-collision (the next seed is tried). Exempt: the stance soles, and a target's hand or foot
  /// against the primitive it touches (Target::primitive), up to contact_tolerance_m.
  std::vector<Obstacle> obstacles;
  double collision_tolerance_m = 0.005;
  double contact_tolerance_m = 0.01;
  /// Optional (empty or dof values): where the robot is, for a motion that should stay near it
  /// (the next pose of a sequence). The damped-least-squares seed starts here instead of at the
  /// rest posture, and this configuration is the second seed.
  Eigen::VectorXd initial;
  /// With `initial`: the motion there is the straight line in joint space from `initial` to the
  /// solution (how a trajectory of two points moves), checked every path_step_rad of the joint that
  /// moves most for self-collision and, with obstacles, against the scene (the rules of the
  /// solution): a solution whose path collides is refused like one that collides itself (the
  /// residuals "path: ..." say where).
  bool check_path = false;
  /// 0.02 rad moves a hand ~1.5 cm at a 0.75 m reach, far less than a plane's 5 cm obstacle box is
  /// thick (kPlaneObstacleThicknessM): no sample step passes through one.
  double path_step_rad = 0.02;
};

struct Residual {
  std::string name;  ///< "right_foot position", "h3 support right_hand orientation", "stability
                     ///< margin", ...
  double value = 0;  ///< violation: 0 when satisfied (m or rad)
  double tolerance = 0;
  /// A collision check (scene, self, along the path): checked on each seed's solution, not a
  /// constraint the solver sees.
  bool collision = false;
  bool satisfied() const { return value <= tolerance; }
};

struct Result {
  enum class Status { solved, infeasible } status = Status::infeasible;
  Eigen::VectorXd q;                ///< best configuration found (the solution when solved)
  std::vector<Residual> residuals;  ///< of q, checked with FK
  double stability_index = 0;       ///< Eq. 2 at q
  double solve_time_s = 0;
  int seeds_tried = 0;
  std::string solver_status;            ///< Ipopt's status of the last solve
  std::vector<Eigen::Isometry3d> X_SE;  ///< each target's TCP at q, in the stance frame
  /// With obstacles: the smallest signed distance of a checked link to the scene at q (m;
  /// negative: the depth it reaches in; intended contacts and the stance soles left out), and
  /// between what ("r_shin / p4 plane"). Infinite without obstacles.
  double scene_clearance_m = std::numeric_limits<double>::infinity();
  std::string scene_clearance_between;
};
const char* to_string(Result::Status s);

/// What a request's time budget counts. thread_cpu (the default): the solver thread's CPU time, so
/// that a loaded machine (other processes on the cores) gives the same solution as an idle one,
/// only later; the tests and CI rely on that. wall: elapsed time, for a caller with a real-time
/// deadline that prefers a worse answer in time.
enum class BudgetClock { thread_cpu, wall };

/// On the thread_cpu clock a solve also ends after this many times its budget in wall time: a
/// machine loaded beyond it (the solver getting under a quarter of a core) gets a worse answer
/// rather than none. 4: the swing door's lean (15 s budget) took 47 s of wall time for 35 seeds
/// beside a second scenario run on 2 cores. A caller waiting for the answer waits this long and
/// its transport's margin.
inline constexpr double kCpuBudgetWallCeiling = 4.0;

/// The budget a request's time_budget_s gives a solve in this build: the same, or, in a build with
/// sanitizers (several times slower), that many times more, for the same compute.
double effective_budget_s(double time_budget_s);

struct Options {
  double stance_width_m = 0;  ///< <= 0: as at the rest posture (same as the reachability maps)
  std::string left_foot = "left_foot", right_foot = "right_foot";
  double position_tolerance_m = 1e-3;
  double orientation_tolerance_rad = 1e-2;
  /// Ipopt options set after afford's own ("name=value", e.g. "limited_memory_max_history=12"):
  /// for tuning; an unknown name or bad value makes solve() throw std::invalid_argument.
  std::vector<std::string> ipopt_options;
  BudgetClock budget_clock = BudgetClock::thread_cpu;
};

class WholeBodyIk {
 public:
  WholeBodyIk(const robot::Robot& robot, Options options = {});
  ~WholeBodyIk();
  WholeBodyIk(const WholeBodyIk&) = delete;
  WholeBodyIk& operator=(const WholeBodyIk&) = delete;
  /// Never throws for an infeasible request: it comes back as Status::infeasible with the best
  /// residuals found within the time budget. Throws std::invalid_argument for an unknown end
  /// effector, a TSR with rotation bounds other than fixed or free-about-z, or both feet as
  /// targets.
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
  /// The worst collision on the joint-space line from request.initial to q (Request::check_path),
  /// end points excluded: "path: scene collision <link> / <obstacle> at <s> %" and "path:
  /// self-collision ..." (values: depth in m, 1 for a self-collision; 0 when clear). Empty
  /// without check_path or initial.
  std::vector<Residual> path_residuals(const Eigen::VectorXd& q, const Request& request) const;
  /// Which links the scene check skips and which contacts it allows, for a request.
  SceneRules scene_rules(const Request& request) const;

  const Eigen::Isometry3d& X_S_left_sole() const { return X_SL_; }
  const Eigen::Isometry3d& X_S_right_sole() const { return X_SR_; }
  /// The kinematic root of double support and of a right step (the left sole at its stance pose):
  /// forward_kinematics with it places a solution q in the stance frame.
  const robot::Root& root() const { return left_root_; }
  /// The root of a request's solutions: the right sole when the left foot steps, else root().
  /// Throws std::invalid_argument when both feet are targets (one must stand).
  const robot::Root& root(const Request& request) const { return support_of(request).root; }

  /// How a request stands: the root sole, whether the right sole is held on its stance pose
  /// (double support), the support polygon's points.
  struct Support {
    robot::Root root;
    bool right_fixed = true;
    std::vector<Eigen::Vector3d> contacts_S;
    int key = 0;  ///< 0 double support, 1 the right foot steps, 2 the left one
  };

 private:
  const robot::Robot& robot_;
  Options options_;
  robot::SelfCollision collision_;
  Eigen::Isometry3d X_SL_, X_SR_;
  robot::Root left_root_;
  int right_link_ = -1;
  Eigen::Isometry3d right_X_LE_;
  Support supports_[3];
  const Support& support_of(const Request& request) const;
  /// The seeds of a request, in the order they are tried.
  std::vector<Eigen::VectorXd> seeds(const Request& request) const;
  /// How one seed's solution q fared: it satisfies every residual, only collision checks fail,
  /// or a constraint of the solver's fails too.
  enum class SeedOutcome { solved, collides, violates };
  /// Takes q into best when it violates less (or satisfies every residual).
  SeedOutcome keep_if_better(const Eigen::VectorXd& q, const Request& request, int ipopt_status,
                             Result& best, double& best_violation) const;

  // Ipopt applications kept between solves (solve() is const and may run on several threads:
  // each call takes a workspace out of the pool and puts it back).
  struct Workspace;
  static constexpr size_t kMaxWorkspaces = 16;
  static constexpr size_t kMaxHintsPerTarget = 3;  // each costs a DLS solve (~0.1 ms)
  std::unique_ptr<Workspace> acquire(int support_key, int rows) const;
  void release(std::unique_ptr<Workspace> ws) const;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<Workspace>> pool_;
};

}  // namespace afford::ik
