// afford-verify: force-based verification of lean/support hypotheses (Sec. 5, Fig. 11-12). Runs
// the verification statechart with its host (afford::verification::Verifier) wired to DDS:
// hypotheses from afford-affordances, requests on afford/verification/request, the IK service for
// the pre-contact configuration, joint trajectories and Cartesian velocities to the robot, wrenches
// and the sensor's status from the force-torque driver (afford-ft-driver: the forces come over
// CAN), results on afford/verification/result, and the chart's states and transitions like every
// statechart (afford/statechart/state, afford/statechart/transitions).
#include <condition_variable>
#include <future>
#include <mutex>

#include <fmt/ranges.h>

#include <afford/affordances/messages.hpp>
#include <afford/core/component.hpp>
#include <afford/core/data_dir.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/ik/messages.hpp>
#include <afford/ik/scene_frames.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/ft_traits.hpp>
#include <afford/msg/ik_traits.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/statechart_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/msg/verification_traits.hpp>
#include <afford/verification/verifier.hpp>

#include "../../component/chart_topics.hpp"

namespace {

namespace sc = afford::statechart;

// What an IK answer violates, for the log ("; violated: path: scene collision ... 0.0120").
std::string violated(const afford::msg::IkReply& r) {
  std::string out;
  for (const auto& x : r.residuals())
    if (!x.satisfied())
      out += fmt::format("{} {} {:.4f}", out.empty() ? "; violated:" : ",", x.name(), x.value());
  return out;
}
namespace ver = afford::verification;
using afford::msg::IkReply;
using afford::msg::IkRequest;
using Clock = ver::Clock;

// The loop's period: timers, the stale-wrench watch and IK answers are looked at this often.
constexpr std::chrono::milliseconds kLoopPeriod{5};

class VerifyComponent final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto file = p.declare<std::string>(
        "chart", afford::data_file("statecharts/verification/verification.scxml"),
        "the verification SCXML");
    const auto data = p.declare<std::vector<std::string>>(
        "data", {},
        "the chart's parameters (name=value: f_min_n, f_max_n, d_max_m, approach_speed_mps, ...)");
    declare_behaviour(p);
    const ver::Params vp = declare_host(p);
    const Topics t = declare_topics(p);
    std::shared_ptr<const sc::Statechart> chart;
    try {
      chart = sc::Statechart::load(file);
    } catch (const sc::ScxmlError& e) {
      throw afford::ParameterError(e.what());
    }
    const auto overrides = sc::parse_data(*chart, data);
    name_ = ctx.name();
    auto& node = ctx.node();
    topics_ = std::make_unique<sc::ChartTopics>(node, name_, file, t.state, t.transitions);
    trajectory_pub_ = node.publish<afford::msg::JointTrajectory>("afford/robot/trajectory",
                                                                 afford::Qos::events());
    cartesian_pub_ = node.publish<afford::msg::CartesianVelocity>("afford/robot/cartesian_velocity",
                                                                  afford::Qos::events());
    result_pub_ = node.publish<afford::msg::VerificationResult>(t.result, afford::Qos::events());
    inputs_pub_ = node.publish<afford::msg::VerificationInputs>(t.inputs, afford::Qos::state());
    sources_ = {t.hypotheses, "afford/robot/state", t.wrench, t.ik_service};
    ik_ = std::make_unique<afford::ServiceClient<IkRequest, IkReply>>(node, t.ik_service);
    verifier_ = std::make_unique<ver::Verifier>(chart, vp, actions(), chart_hooks());
    for (const auto& [k, v] : overrides) verifier_->session().set_data(k, v);
    subscribe(node, t);
    AFFORD_LOG_INFO("verification chart '{}' from {}; verifies {} hypotheses{}", chart->name(),
                    file, fmt::join(affordances_, "/"),
                    auto_verify_ ? " (all reachable, unasked)" : " on request");
  }

  void run(afford::ComponentContext& ctx) override {
    {
      std::lock_guard lock(mutex_);
      verifier_->start(Clock::now());
      topics_->publish(verifier_->session());
    }
    while (!ctx.wait_for_stop(kLoopPeriod)) {
      std::lock_guard lock(mutex_);
      if (plan_pending_ &&
          plan_future_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        plan_pending_ = false;
        const auto r = plan_future_.get();
        const bool solved = r.status == afford::CallStatus::ok && r.reply.status() == "solved";
        const std::string why =
            r.status != afford::CallStatus::ok ? r.error : r.reply.solver_status();
        if (!solved) AFFORD_LOG_WARN("IK for the pre-contact pose: {}{}", why, violated(r.reply));
        verifier_->on_plan(plan_token_, solved, r.reply.joint_names(),
                           Eigen::Map<const Eigen::VectorXd>(r.reply.q().data(),
                                                             static_cast<long>(r.reply.q().size())),
                           why, Clock::now());
      }
      const auto now = Clock::now();
      // A try starts only once the IK service is matched (discovery takes up to seconds): else
      // its plan would fail at once with "no server".
      verifier_->set_planner_available(ik_->server_available());
      auto_verify();
      serve_waiting_request();
      verifier_->advance(now);
      if (verifier_->waiting_for_inputs(now) && now - last_wait_note_ > kWaitNotePeriod) {
        last_wait_note_ = now;
        AFFORD_LOG_INFO("{} hypotheses wait for the robot state, a live wrench and the IK service",
                        verifier_->queued());
      }
      if (!verifier_->last_error().empty() && verifier_->last_error() != reported_error_) {
        reported_error_ = verifier_->last_error();
        AFFORD_LOG_WARN("{}", reported_error_);
        ctx.report_error(reported_error_);
      }
      topics_->publish(verifier_->session());
      publish_inputs(now);
      if (exit_when_done_ && asked_ && !verifier_->busy() && verifier_->queued() == 0) break;
    }
    if (plan_pending_) ik_->abandon(plan_request_id_);
    AFFORD_LOG_INFO("{} results: {} verified, {} rejected, {} aborted", results_, verified_,
                    rejected_, aborted_);
    topics_->flush();
    result_pub_.flush(std::chrono::milliseconds(2000));
  }

 private:
  void declare_behaviour(afford::Parameters& p) {
    affordances_ = p.declare<std::vector<std::string>>(
        "affordances", {"lean", "support"},
        "affordances verified when a request names no hypothesis");
    auto_verify_ = p.declare<bool>(
        "auto_verify", false,
        "verify every reachable hypothesis of the first hypotheses message, unasked");
    exit_when_done_ =
        p.declare<bool>("exit_when_done", false, "end (exit 0) once the queue is done");
    scene_ = p.declare<bool>("scene_collisions", true,
                             "the IK keeps the poses and the joint motions out of the frame's "
                             "primitives (else: out of the robot itself only)");
    scene_wait_s_ = p.declare<double>(
        "scene_wait_s", 30.0,
        "auto_verify: wait this long for hypotheses whose frame's primitives arrived too (s), "
        "then verify the first ones without the scene",
        {.min = 0, .max = 600});
  }

  static ver::Params declare_host(afford::Parameters& p) {
    ver::Params vp;
    vp.command_horizon_s = p.declare<double>(
        "command_horizon_s", vp.command_horizon_s,
        "each Cartesian command runs this long unless renewed (s)", {.min = 0.01});
    vp.admittance_mps_per_n =
        p.declare<double>("admittance", vp.admittance_mps_per_n,
                          "push: speed per N of force error (m/(N s))", {.min = 0});
    vp.push_speed_max_mps = p.declare<double>("push_speed_max", vp.push_speed_max_mps,
                                              "the push never moves faster (m/s)", {.min = 0});
    vp.retract_speed_mps =
        p.declare<double>("retract_speed", vp.retract_speed_mps, "m/s", {.min = 0.001});
    vp.wrench_timeout_s =
        p.declare<double>("wrench_timeout", vp.wrench_timeout_s,
                          "no wrench for this long while trying: stale (s)", {.min = 0.001});
    vp.edge_margin_m = p.declare<double>("edge_margin", vp.edge_margin_m,
                                         "push this far inside a plane (m)", {.min = 0});
    vp.via_offset_m = p.declare<double>(
        "via_offset", vp.via_offset_m,
        "via pose this much further off the surface than the pre-contact pose (m)", {.min = 0});
    vp.joint_speed_radps =
        p.declare<double>("joint_speed", vp.joint_speed_radps,
                          "joint motions are timed for this (rad/s)", {.min = 0.01});
    vp.approach_steps =
        p.declare<int>("approach_steps", vp.approach_steps,
                       "IK steps from the via to the pre-contact pose", {.min = 1, .max = 20});
    vp.ik_attempts = p.declare<int>("ik_attempts", vp.ik_attempts,
                                    "plans (via and pre-contact pose) tried before IK failed, "
                                    "each on another random stream",
                                    {.min = 1, .max = 10});
    vp.ik_time_budget_s =
        p.declare<double>("ik_time_budget", vp.ik_time_budget_s, "s", {.min = 0.01});
    return vp;
  }

  struct Topics {
    std::string hypotheses, primitives, request, result, wrench, status, ik_service, events, state,
        transitions, inputs;
  };
  static Topics declare_topics(afford::Parameters& p) {
    Topics t;
    t.hypotheses = p.declare<std::string>("hypotheses_topic", "afford/affordances/hypotheses",
                                          "AffordanceHypotheses in");
    t.request = p.declare<std::string>("request_topic", "afford/verification/request",
                                       "VerificationRequest in");
    t.result = p.declare<std::string>("result_topic", "afford/verification/result",
                                      "VerificationResult out");
    t.wrench =
        p.declare<std::string>("wrench_topic", "afford/ft/wrench", "WrenchStamped in (the driver)");
    t.status = p.declare<std::string>("status_topic", "afford/ft/status", "FtSensorStatus in");
    t.ik_service = p.declare<std::string>("ik_service", "afford/ik/solve", "IK service");
    t.events = p.declare<std::string>("events_topic", "afford/statechart/events",
                                      "events in (operator: stop)");
    t.state = p.declare<std::string>("state_topic", "afford/statechart/state", "configuration out");
    t.transitions = p.declare<std::string>("transitions_topic", "afford/statechart/transitions",
                                           "transitions out");
    t.primitives = p.declare<std::string>("primitives_topic", "afford/perception/primitives",
                                          "Primitives in (the scene)");
    t.inputs = p.declare<std::string>("inputs_topic", "afford/verification/inputs",
                                      "VerificationInputs out (what it waits for)");
    return t;
  }

  ver::Actions actions() {
    ver::Actions a;
    a.plan = [this](uint64_t token, const afford::ik::Request& r) {
      plan_token_ = token;
      plan_future_ = ik_->call_async(afford::ik::to_msg(r), plan_request_id_);
      plan_pending_ = true;
    };
    a.move_joints = [this](const std::vector<std::string>& joints,
                           const std::vector<Eigen::VectorXd>& points,
                           const std::vector<double>& times) {
      afford::msg::JointTrajectory m;
      afford::msg::stamp(m.header(), ++commands_);
      m.joint_names(joints);
      for (size_t i = 0; i < points.size(); ++i) {
        afford::msg::JointTrajectoryPoint pt;
        pt.positions(std::vector<double>(points[i].data(), points[i].data() + points[i].size()));
        pt.time_from_start_s(times[i]);
        m.points().push_back(pt);
      }
      trajectory_pub_.publish(m);
    };
    a.move_cartesian = [this](const std::string& eef, const Eigen::Vector3d& v_W, double duration) {
      afford::msg::CartesianVelocity m;
      afford::msg::stamp(m.header(), ++commands_);
      m.header().frame_id("world");
      m.end_effector(eef);
      m.linear_mps(afford::msg::to_msg(v_W));
      m.duration_s(duration);
      cartesian_pub_.publish(m);
    };
    a.stop = [this] {
      afford::msg::JointTrajectory m;  // no points: stop
      afford::msg::stamp(m.header(), ++commands_);
      trajectory_pub_.publish(m);
    };
    a.report = [this](const ver::Result& r) { report(r); };
    return a;
  }

  sc::Session::Hooks chart_hooks() {
    sc::Session::Hooks hooks;
    hooks.transition = [this](const std::string& from, const std::string& to,
                              const std::string& event) {
      topics_->on_transition(from, to, event);
      AFFORD_LOG_INFO("{} -> {}{}", from.empty() ? "(start)" : from, to.empty() ? "(internal)" : to,
                      event.empty() ? "" : " on " + event);
    };
    hooks.log = [](const std::string& label, const std::string& text) {
      AFFORD_LOG_INFO("[{}] {}", label, text);
    };
    return hooks;
  }

  void subscribe(afford::Node& node, const Topics& t) {
    subs_.push_back(node.subscribe<afford::msg::AffordanceHypotheses>(
        t.hypotheses, [this](const afford::msg::AffordanceHypotheses& m) { on_hypotheses(m); },
        afford::Qos::events(50)));
    subs_.push_back(node.subscribe<afford::msg::Primitives>(
        t.primitives,
        [this](const afford::msg::Primitives& m) {
          std::lock_guard lock(mutex_);
          scenes_.add(m);
        },
        afford::Qos::events(50)));
    subs_.push_back(node.subscribe<afford::msg::VerificationRequest>(
        t.request, [this](const afford::msg::VerificationRequest& m) { on_request(m); },
        afford::Qos::events()));
    subs_.push_back(node.subscribe<afford::msg::WrenchStamped>(
        t.wrench,
        [this](const afford::msg::WrenchStamped& m) {
          std::lock_guard lock(mutex_);
          verifier_->on_wrench(afford::msg::from_msg(m.wrench()), Clock::now());
        },
        afford::Qos::sensor(50)));
    subs_.push_back(node.subscribe<afford::msg::FtSensorStatus>(
        t.status,
        [this](const afford::msg::FtSensorStatus& m) {
          if (!m.stale()) return;
          std::lock_guard lock(mutex_);
          verifier_->on_sensor_stale(Clock::now());
        },
        afford::Qos::state()));
    subs_.push_back(node.subscribe<afford::msg::RobotState>(
        "afford/robot/state", [this](const afford::msg::RobotState& m) { on_robot(m); },
        afford::Qos::sensor(10)));
    subs_.push_back(node.subscribe<afford::msg::StatechartEvent>(
        t.events,
        [this](const afford::msg::StatechartEvent& m) {
          auto e = sc::event_from_msg(m, name_);
          if (!e) return;
          std::lock_guard lock(mutex_);
          verifier_->on_event(std::move(*e), Clock::now());
        },
        afford::Qos::events()));
  }

  // Called with mutex_ held (from the verifier's report action).
  void report(const ver::Result& r) {
    ++results_;
    verified_ += r.decision == "verified";
    rejected_ += r.decision == "rejected";
    aborted_ += r.decision == "aborted";
    AFFORD_LOG_INFO(
        "hypothesis {} ({} {}): {} ({}), peak {:.1f} N, displacement {:.1f} mm, {:.1f} s",
        r.hypothesis_id, r.affordance, r.end_effector, r.decision, r.reason, r.peak_force_n,
        r.displacement_m * 1e3, r.duration_s);
    afford::msg::VerificationResult m;
    afford::msg::stamp(m.header(), results_);
    m.header().frame_id("world");
    m.hypothesis_id(static_cast<uint32_t>(r.hypothesis_id));
    m.affordance(r.affordance);
    m.end_effector(r.end_effector);
    m.decision(r.decision);
    m.reason(r.reason);
    m.peak_force_n(r.peak_force_n);
    m.displacement_m(r.displacement_m);
    m.contact_force_n(r.contact_force_n);
    m.p_W_target(afford::msg::to_msg(r.p_W_target));
    m.p_W_contact(afford::msg::to_msg(r.p_W_contact));
    m.approach_W(afford::msg::to_msg(r.approach_W));
    m.duration_s(r.duration_s);
    for (const auto& s : r.profile) {
      afford::msg::ForceSample x;
      x.t_s(s.t_s);
      x.force_n(s.force_n);
      x.displacement_m(s.displacement_m);
      m.profile().push_back(x);
    }
    result_pub_.publish(m);
  }

  // The frame's scene (issue 17), nullopt while its primitives are not here (mutex_ held).
  std::optional<std::vector<afford::ik::Obstacle>> scene_of(
      const afford::msg::AffordanceHypotheses& m) {
    if (!scene_) return std::vector<afford::ik::Obstacle>{};
    try {
      return scenes_.obstacles_of(m);
    } catch (const std::exception& e) {
      AFFORD_LOG_WARN("the frame's primitives are malformed ({}): no scene for the IK", e.what());
      return std::vector<afford::ik::Obstacle>{};
    }
  }

  void on_hypotheses(const afford::msg::AffordanceHypotheses& m) {
    std::lock_guard lock(mutex_);
    latest_msg_ = m;
    latest_.clear();
    for (const auto& h : m.hypotheses()) {
      try {
        latest_.push_back({ver::candidate_of(afford::affordances::from_msg(h)), h.reachable()});
      } catch (const std::invalid_argument& e) {
        AFFORD_LOG_WARN("hypothesis {} ignored: {}", h.id(), e.what());
      }
    }
    if (!first_hypotheses_) first_hypotheses_ = std::chrono::steady_clock::now();
    auto_verify();
    serve_waiting_request();
  }

  // A request waits for hypotheses whose frame's primitives are here too, at most scene_wait_s
  // (mutex_ held; called at every loop cycle).
  void serve_waiting_request() {
    if (!waiting_request_ || latest_.empty()) return;
    const bool waited = std::chrono::steady_clock::now() - request_time_ >=
                        std::chrono::duration<double>(scene_wait_s_);
    if (!scene_here() && !waited) return;
    auto r = std::move(*waiting_request_);
    waiting_request_.reset();
    handle(r);
  }

  // auto_verify takes the latest hypotheses once their frame's primitives are here too (the two
  // topics' messages may come in either order), or after scene_wait_s without them (a verifier
  // started after the frame's primitives went out). Called at every loop cycle (mutex_ held).
  void auto_verify() {
    if (!auto_verify_ || asked_ || !latest_msg_) return;
    const bool waited = std::chrono::steady_clock::now() - *first_hypotheses_ >=
                        std::chrono::duration<double>(scene_wait_s_);
    if (!scene_here() && !waited) return;
    asked_ = true;
    enqueue_default("the first hypotheses");
  }

  // The latest hypotheses' frame's primitives are here (or no scene is wanted): a cheap look-up,
  // polled every loop cycle while something waits for them (mutex_ held).
  bool scene_here() const { return !scene_ || scenes_.has(latest_msg_->header()); }

  // Candidates of the latest hypotheses, with their frame's scene, to the verifier (mutex_ held).
  void enqueue(std::vector<ver::Candidate> out) {
    const auto obstacles = scene_of(*latest_msg_);
    if (!obstacles)
      AFFORD_LOG_WARN(
          "no Primitives message of the hypotheses' frame (seq {}) arrived: the IK checks the "
          "poses and motions against the robot itself only",
          latest_msg_->header().seq());
    for (auto& c : out) c.obstacles = obstacles.value_or(std::vector<afford::ik::Obstacle>{});
    verifier_->enqueue(std::move(out));
  }

  void on_request(const afford::msg::VerificationRequest& m) {
    std::lock_guard lock(mutex_);
    asked_ = true;
    waiting_request_ = m;
    request_time_ = std::chrono::steady_clock::now();
    if (latest_.empty()) AFFORD_LOG_INFO("verification request: it waits for the first hypotheses");
    serve_waiting_request();
  }

  // mutex_ held.
  void handle(const afford::msg::VerificationRequest& m) {
    if (m.hypothesis_ids().empty()) return enqueue_default("a request");
    std::vector<ver::Candidate> out;
    for (uint32_t id : m.hypothesis_ids()) {
      const auto it = std::find_if(latest_.begin(), latest_.end(), [&](const auto& x) {
        return x.first.id == static_cast<int>(id);
      });
      if (it == latest_.end())
        AFFORD_LOG_WARN("verification request: the latest hypotheses have no id {}", id);
      else
        out.push_back(it->first);
    }
    AFFORD_LOG_INFO("verifying {} hypotheses on request", out.size());
    enqueue(std::move(out));
  }

  // Every reachable hypothesis of the verified affordances (mutex_ held).
  void enqueue_default(const char* why) {
    std::vector<ver::Candidate> out;
    for (const auto& [c, reachable] : latest_)
      if (reachable &&
          std::find(affordances_.begin(), affordances_.end(), c.affordance) != affordances_.end())
        out.push_back(c);
    std::vector<int> ids;
    for (const auto& c : out) ids.push_back(c.id);
    AFFORD_LOG_INFO("verifying {} reachable hypotheses of {}: {}", out.size(), why,
                    fmt::join(ids, ", "));
    enqueue(std::move(out));
  }

  // What a try needs and its state (mutex_ held): on a change of a ready flag, and every
  // kInputsPeriod for the ages.
  void publish_inputs(Clock::time_point now) {
    afford::msg::VerificationInputs m;
    m.verifier(name_);
    std::vector<afford::msg::VerificationInput> inputs;
    afford::msg::VerificationInput h;
    h.name("hypotheses");
    h.ready(latest_msg_.has_value());
    h.detail(latest_msg_ ? fmt::format("{} hypotheses (frame {})", latest_.size(),
                                       latest_msg_->header().seq())
                         : "none yet");
    inputs.push_back(h);
    for (const auto& x : verifier_->input_states(now)) {
      afford::msg::VerificationInput i;
      i.name(x.name);
      i.ready(x.ready);
      i.detail(x.detail);
      inputs.push_back(i);
    }
    std::vector<bool> ready;
    for (size_t k = 0; k < inputs.size(); ++k) {
      inputs[k].source(k < sources_.size() ? sources_[k] : "");
      ready.push_back(inputs[k].ready());
    }
    if (ready == last_ready_ && now - last_inputs_ < kInputsPeriod) return;
    last_ready_ = ready;
    last_inputs_ = now;
    m.inputs(inputs);
    m.queued(static_cast<uint32_t>(verifier_->queued()));
    m.busy(verifier_->busy());
    afford::msg::stamp(m.header(), ++inputs_seq_);
    inputs_pub_.publish(m);
  }

  void on_robot(const afford::msg::RobotState& m) {
    ver::RobotView v;
    v.X_WS = afford::msg::from_msg(m.X_WS());
    v.joint_names = m.joint_names();
    v.q = Eigen::Map<const Eigen::VectorXd>(m.positions().data(),
                                            static_cast<long>(m.positions().size()));
    for (const auto& e : m.end_effectors()) v.X_WE[e.name()] = afford::msg::from_msg(e.X_WE());
    v.moving = m.motion() != "idle";
    std::lock_guard lock(mutex_);
    verifier_->on_robot(v, Clock::now());
  }

  std::string name_, reported_error_;
  std::vector<std::string> affordances_;
  bool auto_verify_ = false, exit_when_done_ = false, asked_ = false;
  std::unique_ptr<sc::ChartTopics> topics_;
  std::unique_ptr<ver::Verifier> verifier_;
  std::unique_ptr<afford::ServiceClient<IkRequest, IkReply>> ik_;
  std::future<afford::CallResult<IkReply>> plan_future_;
  uint64_t plan_token_ = 0, plan_request_id_ = 0, commands_ = 0;
  bool plan_pending_ = false;
  static constexpr std::chrono::seconds kWaitNotePeriod{5};
  Clock::time_point last_wait_note_{};
  bool scene_ = true;
  double scene_wait_s_ = 30.0;
  afford::ik::SceneFrames scenes_;  // the last frames' primitives
  std::optional<std::chrono::steady_clock::time_point> first_hypotheses_;
  std::optional<afford::msg::AffordanceHypotheses> latest_msg_;
  std::vector<std::pair<ver::Candidate, bool>> latest_;  // the latest hypotheses, reachable or not
  std::optional<afford::msg::VerificationRequest> waiting_request_;
  std::chrono::steady_clock::time_point request_time_{};
  int results_ = 0, verified_ = 0, rejected_ = 0, aborted_ = 0;
  afford::Publisher<afford::msg::JointTrajectory> trajectory_pub_;
  afford::Publisher<afford::msg::CartesianVelocity> cartesian_pub_;
  afford::Publisher<afford::msg::VerificationResult> result_pub_;
  afford::Publisher<afford::msg::VerificationInputs> inputs_pub_;
  static constexpr std::chrono::seconds kInputsPeriod{1};
  std::vector<std::string> sources_;  // of the inputs, in publish_inputs' order
  std::vector<bool> last_ready_;
  Clock::time_point last_inputs_{};
  uint64_t inputs_seq_ = 0;
  std::vector<afford::Subscription> subs_;
  std::mutex mutex_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-verify",
      "Force-based verification of lean/support hypotheses (the verification statechart)",
      [] { return std::make_unique<VerifyComponent>(); });
}
