// The verification statechart (statecharts/verification/verification.scxml) in virtual time
// against the contact simulation of the swing door (Fig. 12): a host plays the IK service and the
// robot (a hand moving along the hypothesis' surface normal, pushing with a force ramp) and feeds
// the chart the wrench of ContactSim. The locked wing is verified, the free wing rejected; every
// safety abort (stale wrench, overforce, IK failure, timeout, operator stop) ends with the hand
// retracted and the result reported. The same chart runs in afford-statechart.
#include <cmath>

#include <gtest/gtest.h>

#include <afford/sim/contact.hpp>
#include <afford/statechart/statechart.hpp>

namespace {

namespace sc = afford::statechart;
namespace sim = afford::sim;
using namespace std::chrono_literals;
using Time = sc::Session::Clock::time_point;

const std::string kChart = std::string(AFFORD_STATECHARTS_DIR) + "/verification/verification.scxml";
const std::string kScenes = AFFORD_SCENES_DIR;

constexpr double kTick_s = 0.01;            // the host's cycle (100 Hz wrench events)
constexpr double kMaxPushSpeed_mps = 0.02;  // the compliant push never moves faster
constexpr double kRetractSpeed_mps = 0.05;

enum class Fault { none, stale_wrench, ik_fails, robot_never_arrives, operator_stop };

// The robot and IK as the chart sees them, on one hypothesis: a surface point and its normal.
struct Host {
  Host(const sim::Scene& scene, Eigen::Vector3d surface_W, Eigen::Vector3d normal_W, Fault fault)
      : contact(scene), p_surface(std::move(surface_W)), n(normal_W.normalized()), fault(fault) {}

  // The hand's contact point: s metres from the pre-contact point along -n.
  Eigen::Vector3d hand() const { return p_surface + n * (offset - s); }
  double force() const { return contact.at(hand()).f_W.norm(); }

  bool on_send(const sc::Send& x) {
    sends.push_back(x.event);
    if (x.event == "ik.plan") pending.push_back(fault == Fault::ik_fails ? "ik.failed" : "ik.done");
    if (x.event == "robot.move_pre") {
      offset = std::get<double>(x.params.at("offset"));
      if (fault != Fault::robot_never_arrives) {
        s = 0;
        pending.push_back("robot.arrived");
      }
    }
    if (x.event == "robot.approach") {
      mode = Mode::approach;
      speed = std::get<double>(x.params.at("speed"));
      distance = std::get<double>(x.params.at("distance"));
    }
    if (x.event == "robot.push") {
      mode = Mode::push;
      rate = std::get<double>(x.params.at("rate"));
      f_cmd = force();
      s_push = s;
    }
    if (x.event == "robot.hold") mode = Mode::still;
    if (x.event == "robot.retract") mode = Mode::retract;
    if (x.event == "result") result = x.params;
    return true;
  }

  // One cycle of the robot: move, then what the wrist measures.
  void step() {
    if (mode == Mode::approach) {
      s = std::min(distance, s + speed * kTick_s);
      if (s == distance) {  // the end of the approach: the host reports it
        mode = Mode::still;
        pending.push_back("robot.arrived");
      }
    }
    if (mode == Mode::push) {
      // A force-controlled push: advance until the contact force meets the ramping command, no
      // faster than the push speed.
      f_cmd += rate * kTick_s;
      const double s_end = s + kMaxPushSpeed_mps * kTick_s;
      while (s < s_end && force() < f_cmd) s += 1e-5;
    }
    if (mode == Mode::retract) {
      s = std::max(0.0, s - kRetractSpeed_mps * kTick_s);
      if (s == 0) {
        mode = Mode::still;
        pending.push_back("robot.arrived");
      }
    }
    peak_force = std::max(peak_force, force());
  }

  enum class Mode { still, approach, push, retract } mode = Mode::still;
  sim::ContactSim contact;
  Eigen::Vector3d p_surface, n;
  Fault fault;
  double s = 0, s_push = 0, speed = 0, distance = 0, rate = 0, f_cmd = 0, peak_force = 0;
  double offset = 1.0;  // the hand starts 1 m off the surface
  std::vector<std::string> pending, sends;
  std::map<std::string, sc::Value> result;
};

struct Run {
  std::map<std::string, sc::Value> result;
  double peak_force = 0;
  bool retracted = false;
  std::vector<std::string> sends;
  double seconds = 0;
};

Run verify(const std::string& wing, Fault fault, std::map<std::string, sc::Value> params = {}) {
  const auto scene = sim::Scene::load(kScenes + "/swing-door.yaml");
  const sim::Object* o = nullptr;
  for (const auto& x : scene.objects)
    if (x.name == wing) o = &x;
  // The hypothesis: the wing's face towards the robot, 0.4 m from the hinge side, 1.1 m high.
  const Eigen::Vector3d surface = o->X_WO * Eigen::Vector3d(-0.02, 0.1, 0.075);
  const Eigen::Vector3d normal = o->X_WO.linear() * Eigen::Vector3d(-1, 0, 0);
  Host host(scene, surface, normal, fault);
  sc::Session::Hooks hooks;
  hooks.send = [&](const sc::Send& x) { return host.on_send(x); };
  sc::Session chart(sc::Statechart::load(kChart), hooks);
  for (const auto& [k, v] : params) chart.set_data(k, v);
  Time t{};
  chart.start(t);
  chart.submit({"verify", {{"hypothesis", std::string("h1 lean ") + wing}}}, t);
  Run run;
  for (int tick = 0; tick < 6000 && host.result.empty(); ++tick) {
    t += std::chrono::milliseconds(10);
    host.step();
    auto pending = std::move(host.pending);
    host.pending.clear();
    for (const auto& e : pending) chart.submit({e, {}}, t);
    const bool pushing = host.mode == Host::Mode::push;
    if (fault == Fault::stale_wrench && pushing && host.s - host.s_push > 0) {
      chart.submit({"wrench.stale", {}}, t);  // the driver's status went stale: no more wrenches
    } else {
      chart.submit({"wrench", {{"force", host.force()}, {"displacement", pushing ? host.s - host.s_push : 0.0}}}, t);
    }
    if (fault == Fault::operator_stop && pushing) chart.submit({"stop", {}}, t);
    chart.advance(t);
    run.seconds = tick * kTick_s;
  }
  run.result = host.result;
  run.peak_force = host.peak_force;
  run.retracted = host.s == 0 && host.force() == 0 && host.mode == Host::Mode::still;
  run.sends = host.sends;
  EXPECT_TRUE(chart.in("idle")) << "back to idle after the report";
  return run;
}

std::string text(const std::map<std::string, sc::Value>& r, const std::string& k) {
  const auto it = r.find(k);
  return it == r.end() ? "<none>" : sc::to_string(it->second);
}
double number(const std::map<std::string, sc::Value>& r, const std::string& k) {
  return std::get<double>(r.at(k));
}

TEST(VerificationStatechart, LockedWingIsVerified) {
  const auto r = verify("door_left", Fault::none);
  ASSERT_EQ(text(r.result, "decision"), "verified") << text(r.result, "reason");
  EXPECT_GE(number(r.result, "peak_n"), 20.0);
  EXPECT_LE(number(r.result, "displacement_m"), 0.01);
  EXPECT_LT(r.peak_force, 60.0);
  EXPECT_TRUE(r.retracted);
  EXPECT_EQ(text(r.result, "hypothesis"), "h1 lean door_left");
  std::printf("locked wing: verified, peak %.1f N, displacement %.2f mm, %.2f s\n", number(r.result, "peak_n"),
              number(r.result, "displacement_m") * 1e3, r.seconds);
}

TEST(VerificationStatechart, FreeWingIsRejected) {
  const auto r = verify("door_right", Fault::none);
  ASSERT_EQ(text(r.result, "decision"), "rejected") << text(r.result, "reason");
  // The wing turns away with ~0.1 N: never the 3 N of a felt contact, all along the approach.
  EXPECT_EQ(text(r.result, "reason"), "no resistance along the approach");
  EXPECT_LT(r.peak_force, 3.0);
  EXPECT_GT(r.peak_force, 0.0) << "it was touched";
  EXPECT_TRUE(r.retracted);
  std::printf("free wing: rejected, peak %.2f N over the approach, %.2f s\n", r.peak_force, r.seconds);
}

TEST(VerificationStatechart, EverySafetyAbortRetracts) {
  struct Case {
    Fault fault;
    std::map<std::string, sc::Value> params;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {Fault::stale_wrench, {}, "wrench stale"},
      {Fault::none, {{"f_max_n", 15.0}}, "force above f_max"},  // overforce before f_min is reached
      {Fault::ik_fails, {}, "IK failed"},
      {Fault::robot_never_arrives, {}, "timeout in move_pre"},
      {Fault::operator_stop, {}, "operator stop"},
  };
  for (const auto& c : cases) {
    const auto r = verify("door_left", c.fault, c.params);
    EXPECT_EQ(text(r.result, "decision"), "aborted") << c.reason;
    EXPECT_EQ(text(r.result, "reason"), c.reason);
    EXPECT_TRUE(r.retracted) << c.reason << ": the hand is left pushing";
    EXPECT_EQ(std::count(r.sends.begin(), r.sends.end(), "robot.retract"), 1) << c.reason;
    if (c.reason == "force above f_max") {
      EXPECT_LT(r.peak_force, 15.0 + 5.0) << "stopped within one cycle";
    }
  }
}

}  // namespace
