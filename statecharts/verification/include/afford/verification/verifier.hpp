#pragma once
// The host of the verification statechart (statecharts/verification/verification.scxml): it runs
// the chart on one hypothesis after the other and carries out what the chart sends: the IK request
// for the pre-contact configuration, the joint motion there, the guarded approach along the surface
// normal, the force-controlled push (an admittance law on the measured force), the hold and the
// retract; it turns wrenches and robot states into the chart's events ("wrench" with force and
// displacement, "wrench.stale", "robot.arrived", "ik.done" / "ik.failed") and reports each try.
//
// No DDS here: the process (afford-verify) wires Actions and the on_* inputs to topics and the IK
// service; the tests wire them to RobotSim, ContactSim and WholeBodyIk in virtual time.
//
// Frames: W world, S stance (RobotState.X_WS); the hypotheses' TSRs are in S. Units: m, s, N, rad.
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/affordances/hypotheses.hpp>
#include <afford/ik/ik.hpp>
#include <afford/ik/scene.hpp>
#include <afford/statechart/statechart.hpp>

namespace afford::verification {

using Clock = statechart::Session::Clock;
using Wrench = Eigen::Matrix<double, 6, 1>;  ///< force (N), torque (N m) at the wrist sensor

/// A hypothesis to verify (affordances::Hypothesis or the AffordanceHypothesis message).
struct Candidate {
  int id = 0;
  std::string affordance;    ///< "lean", "support", "hold"
  std::string end_effector;  ///< e.g. "right_hand"
  /// In S. A plane's: the region frame's z is the surface normal; a cylinder's (along_axis): z is
  /// the axis, T_we puts the palm on the surface.
  affordances::Tsr tsr;
  std::vector<Eigen::Isometry3d> pose_hints;  ///< X_SE, best first (Sec. 3.3)
  /// Planes: the perceived surface, convex, in the xy plane of tsr's frame W (counter-clockwise);
  /// empty: only the extent box of tsr.bounds is known.
  std::vector<Eigen::Vector2d> outline_W;
  /// The scene of the hypothesis' frame in S (ik::obstacles_of its primitives; empty: unknown):
  /// the IK keeps the pre-contact and via poses, and the joint motions between them and from
  /// where the robot is, out of it (issue 17).
  std::vector<ik::Obstacle> obstacles;
};

/// `p` moved towards the centroid of the convex polygon `outline` (counter-clockwise) just until
/// it is `margin_m` inside every edge; the centroid where the polygon is narrower than that. An
/// outline of fewer than 3 points leaves p as it is.
Eigen::Vector2d keep_inside(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& p,
                            double margin_m);

/// Whether a region runs along its frame's z (a cylinder's axis: a hand wrapped around it, the
/// hold of a handrail) rather than over its xy plane (a plane's extent).
bool along_axis(const affordances::Tsr& tsr);

/// The surface point a pre-contact target (one pose, from Verifier::pre_contact_target) touches
/// when it moves offset_m along -n_S: its TCP's position moved back onto the surface.
Eigen::Vector3d touch_point(const ik::Target& target, const Eigen::Vector3d& n_S, double offset_m);

/// The surface points a try may push (in S), in the order its plans try them: the medoid of the
/// candidate's pose hints first, then the other hints nearest the hand first (a plan that failed
/// is retried at a point the hand reaches more easily: a wing seen whole puts the medoid where the
/// other hand would lean); on a bar (along_axis) the hints nearest the hand first; without hints,
/// the hand's position (then moved onto the region).
std::vector<Eigen::Vector3d> push_points(const Candidate& c, const Eigen::Vector3d& p_S_hand);

/// The candidate of a hypothesis of the affordance library (pose hints: its best poses).
Candidate candidate_of(const affordances::Hypothesis& h);

struct Params {
  /// Every Cartesian command runs this long unless renewed (renewed at every robot state): a
  /// verifier that dies or stalls leaves an arm that stops by itself.
  double command_horizon_s = 0.05;
  /// Push: v = admittance * (F_cmd - |F|) along the approach, F_cmd ramping at the chart's rate.
  /// 5e-4 m/(N s) against the 20 kN/m contact of the simulation is a 0.1 s time constant, slow
  /// enough for ~30 ms of sensing latency.
  double admittance_mps_per_n = 5e-4;
  double push_speed_max_mps = 0.02;  ///< the push never moves faster
  double retract_speed_mps = 0.05;
  /// No wrench for this long while trying counts as a stale wrench (a dead driver publishes no
  /// status either). 0.1 s: 100 sensor periods at 1 kHz, 10 at the emulated VM's worst.
  double wrench_timeout_s = 0.1;
  /// Pre-contact targets stay this far inside a plane's extent, so the palm meets the surface and
  /// not its edge (a hand is ~0.1 m wide).
  double edge_margin_m = 0.1;
  double arrive_tolerance_rad = 0.01;  ///< joints within this of the target: arrived
  /// The joint motion to the pre-contact configuration is timed for this speed of the joint that
  /// moves most (the robot's own limits still apply).
  double joint_speed_radps = 0.5;
  double retract_tolerance_m = 1e-3;  ///< back at the pre-contact plane within this
  double ik_time_budget_s = 2.0;
  /// Plans (the via and the pre-contact pose) tried before "IK failed", each on another random
  /// seed stream of the IK: with the joint lines checked against the scene, one stream's solutions
  /// may all sweep too near a surface while another's do not.
  int ik_attempts = 3;
  /// The hand goes to the pre-contact pose through a via pose this much further off the same
  /// surface point (an IK solution of its own): a joint-space motion bulges, and from the via
  /// pose on it runs nearly along the normal, so it does not sweep through the surface or what is
  /// beside it.
  double via_offset_m = 0.2;
  /// The via -> pre-contact line is planned in this many IK steps along the normal, each from the
  /// last: one straight joint line between the two ends can swing the torso far from the
  /// Cartesian line (the head reached into the other wing half way, in a loaded run), short ones
  /// cannot. 4 steps of 5 cm.
  int approach_steps = 4;
  size_t profile_points = 100;  ///< the force profile of a result is resampled to at most this
};

/// What the verifier reads of the robot state.
struct RobotView {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  std::vector<std::string> joint_names;
  Eigen::VectorXd q;
  std::map<std::string, Eigen::Isometry3d> X_WE;  ///< every TCP in the world
  bool moving = false;                            ///< a trajectory or Cartesian motion runs
};

struct ForceSample {
  double t_s = 0, force_n = 0, displacement_m = 0;
};

struct Result {
  int hypothesis_id = 0;
  std::string affordance, end_effector, decision, reason;
  double peak_force_n = 0, displacement_m = 0, contact_force_n = 0, duration_s = 0;
  Eigen::Vector3d p_W_contact = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_target =
      Eigen::Vector3d::Zero();  ///< the surface point aimed at (zeros: not planned)
  Eigen::Vector3d approach_W = Eigen::Vector3d::Zero();
  std::vector<ForceSample> profile;
};

/// What the verifier does to the world. Every one must be set.
struct Actions {
  /// Start an IK solve; answer with Verifier::on_plan(token, ...) (later, from any thread that
  /// also makes the other calls).
  std::function<void(uint64_t token, const ik::Request& request)> plan;
  /// Move the named joints through the points (values of `joints`), arriving at each at its time
  /// from now (or later: the robot's speed limits).
  std::function<void(const std::vector<std::string>& joints,
                     const std::vector<Eigen::VectorXd>& points,
                     const std::vector<double>& times_s)>
      move_joints;
  /// Move a TCP at v_W for duration_s (0: stop), orientation held.
  std::function<void(const std::string& end_effector, const Eigen::Vector3d& v_W,
                     double duration_s)>
      move_cartesian;
  /// Stop any joint motion.
  std::function<void()> stop;
  std::function<void(const Result&)> report;
};

class Verifier {
 public:
  /// hooks: the chart's transition/log/configuration hooks for the host to publish (send is the
  /// verifier's own). Throws std::invalid_argument for an incomplete Actions.
  Verifier(std::shared_ptr<const statechart::Statechart> chart, Params params, Actions actions,
           statechart::Session::Hooks hooks = {});

  statechart::Session& session() { return session_; }
  const statechart::Session& session() const { return session_; }
  void start(Clock::time_point now);

  /// Queues hypotheses; they are tried one after the other, each once a robot state has come and
  /// while wrenches come (a try never starts without a live sensor).
  void enqueue(std::vector<Candidate> candidates);
  size_t queued() const { return queue_.size(); }
  /// A try is under way (from the verify event to the report).
  bool busy() const { return current_.has_value(); }
  /// Hypotheses wait: no robot state yet, or no wrench within wrench_timeout (for the host to say).
  bool waiting_for_inputs(Clock::time_point now) const {
    return !current_ && !queue_.empty() && (!robot_ || !sensor_live(now) || !planner_available_);
  }
  /// One input a try needs (the robot state, a live wrench, the planner) and its state, for the
  /// host to show (afford/verification/inputs).
  struct InputState {
    std::string name;
    bool ready = false;
    std::string detail;
  };
  std::vector<InputState> input_states(Clock::time_point now) const;
  /// Whether Actions::plan can be answered now (a host whose IK is a service: a server is
  /// matched); tries wait while it is not. True unless the host says otherwise.
  void set_planner_available(bool available) { planner_available_ = available; }

  void on_robot(const RobotView& state, Clock::time_point now);
  void on_wrench(const Wrench& w_S, Clock::time_point now);
  /// The sensor's driver says its samples are stale.
  void on_sensor_stale(Clock::time_point now);
  /// The answer to Actions::plan. q: values of `joints` (the pre-contact configuration).
  void on_plan(uint64_t token, bool solved, const std::vector<std::string>& joints,
               const Eigen::VectorXd& q, const std::string& message, Clock::time_point now);
  /// Why the last send the verifier could not carry out failed ("" if none).
  const std::string& last_error() const { return last_error_; }
  /// Operator and other events for the chart ("stop").
  void on_event(statechart::Event e, Clock::time_point now);
  /// Timers, the stale-wrench watch and the next hypothesis; call at least every few ms.
  void advance(Clock::time_point now);

  /// The pre-contact IK target of a candidate: its TSR moved `offset_m` off the surface towards
  /// the hand at p_S_hand, kept edge_margin inside a plane's extent; the pose hints moved alike.
  /// Also gives the unit surface normal n_S pointing towards the hand. With p_S_at, the target's
  /// position is fixed to the region's point under p_S_at (free rotation about the normal kept),
  /// edge_margin inside the plane's outline where the candidate has one (else its extent box).
  /// A cylinder's (along_axis): the one pose of its region at p_S_at's height along the axis
  /// (edge_margin inside its ends), the palm on the bar from above (an upright bar: from where
  /// p_S_at is about the axis), moved offset_m along the palm normal.
  ik::Target pre_contact_target(const Candidate& c, double offset_m,
                                const Eigen::Vector3d& p_S_hand, Eigen::Vector3d* n_S,
                                const Eigen::Vector3d* p_S_at = nullptr) const;

 private:
  enum class Mode { none, joints, approach, push, hold, retract, retract_joints };
  struct Try {
    Candidate candidate;
    Clock::time_point started;
    uint64_t plan_token = 0;
    int plan_attempt = 0;  ///< 0 for the first plan, counting the retries
    double offset_m = 0;
    Eigen::Vector3d p_S_hand = Eigen::Vector3d::Zero(), p_S_surface = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> push_points;   ///< p_S_surface of each plan attempt, in turn
    std::optional<Eigen::Vector3d> p_S_target;  ///< the surface point pushed, once planned
    std::vector<std::string> joints;
    Eigen::VectorXd q_via, q_pre;          ///< q_via empty until the via pose is solved
    std::vector<Eigen::VectorXd> q_steps;  ///< between the via and the pre-contact pose
    /// Where the joint motion began (empty before it): every retract ends there, so each try
    /// starts like the first (an arm left at one wing's via pose swept into the other wing on a
    /// joint-space line, and its IK started far from the answer).
    Eigen::VectorXd q_start;
    Eigen::Vector3d n_S = Eigen::Vector3d::Zero();
    std::optional<Eigen::Vector3d> p_W_pre;  ///< the TCP at the pre-contact pose, once there
    Eigen::Vector3d d_W =
        Eigen::Vector3d::Zero();  ///< approach direction (unit, towards the surface)
    std::optional<Eigen::Vector3d> p_W_contact;
    double contact_force_n = 0;
    Mode mode = Mode::none;
    double approach_speed = 0, approach_distance = 0, push_rate = 0, f_push_start = 0;
    Clock::time_point push_started;
    bool stale_sent = false;
    std::vector<ForceSample> profile;
  };

  /// A wrench came within wrench_timeout.
  bool sensor_live(Clock::time_point now) const {
    return last_wrench_ &&
           now - *last_wrench_ <= std::chrono::duration<double>(params_.wrench_timeout_s);
  }
  bool on_send(const statechart::Send& s);
  /// Events made while the session runs (from on_send) wait in pending_ until the session call
  /// returns (the session is not re-entrant); flush() submits them.
  void submit(statechart::Event e);
  void flush();
  const Eigen::Isometry3d* tcp() const;  ///< of the current try's end effector
  double travel() const;                 ///< (p_TCP - p_pre) . d: how far past the pre-contact pose
  void command(Clock::time_point now);   ///< the Cartesian command of the mode, renewed
  void finish(const statechart::Send& s);
  /// initial: the configuration to stay near (the robot's, then the via pose's), in the order of
  /// the robot state's joints (the IK and the robot load the same description).
  void request_plan(const ik::Target& target, const Eigen::VectorXd& initial);
  /// The via pose's request (the first of a plan; again on a retry).
  void request_via();
  /// The next step from the via towards the pre-contact pose, from q_prev (the last one solved).
  void request_step(const Eigen::VectorXd& q_prev);
  /// The checked joint path: start, via, steps, pre-contact (those known).
  std::vector<Eigen::VectorXd> joint_path() const;
  /// Moves back along the checked path from q_now to the start (through every point before the
  /// segment nearest q_now).
  void retract_along_path(const Eigen::VectorXd& q_now);
  // The robot state's values of `joints` (throws std::invalid_argument for a joint it lacks).
  Eigen::VectorXd joints_now(const std::vector<std::string>& joints) const;
  double joint_time(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;

  bool planner_available_ = true;
  Params params_;
  Actions actions_;
  statechart::Session session_;
  std::vector<Candidate> queue_;
  std::optional<Try> current_;
  std::optional<RobotView> robot_;
  Clock::time_point now_{};
  std::optional<Clock::time_point> last_wrench_;
  double force_n_ = 0;
  uint64_t next_token_ = 1;
  bool started_ = false, in_session_ = false;
  std::deque<statechart::Event> pending_;
  std::string last_error_;
};

/// The force profile resampled to at most n points evenly spaced in time (the last value at or
/// before each point; the peak of the profile is kept).
std::vector<ForceSample> resample(const std::vector<ForceSample>& profile, size_t n);

}  // namespace afford::verification
