// afford-verify as a process among the others, over DDS (no CAN: the wrench comes straight from
// afford-sim-contact; swing_door_test runs it through the CAN driver in the vcan VM): the swing
// door's hypotheses from camera -> perception -> affordances, asked for with `afford verify`; an
// operator stop sent with `afford statechart send stop` while pushing, and a wrench source killed
// while pushing, each end with an aborted result and the hand back off the surface, and the
// verification goes on with the next hypothesis. Results and transitions are read like a user
// would (`afford topic echo`).
#include <condition_variable>
#include <mutex>
#include <optional>

#include <gtest/gtest.h>

#include <afford/core/node.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/statechart_traits.hpp>
#include <afford/msg/verification_traits.hpp>
#include <afford/reachability/generator.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;

const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";
const std::string kScene = std::string(AFFORD_SCENES_DIR) + "/swing-door.yaml";

class VerifyProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto robot = afford::robot::Robot::load(kRobot);
    map_ = afford::reachability::generate_maps(
        robot, {afford::reachability::coarse_options("right_hand")},
        "/tmp/afford-verify-process-" + std::to_string(::getpid()) + "-")[0];
  }
  static void TearDownTestSuite() { std::remove(map_.c_str()); }

  enum class Fault { operator_stop, wrench_source_dies };

  struct Seen {
    std::vector<afford::msg::VerificationResult> results;
    std::vector<std::string> transitions;
    Eigen::Vector3d tcp = Eigen::Vector3d::Zero();
  };

  static void run(Fault fault) {
    afford::Node node(afford::Node::Options{"verify-process-test", std::nullopt, std::nullopt});
    std::mutex m;
    std::condition_variable cv;
    Seen seen;
    auto s1 = node.subscribe<afford::msg::VerificationResult>(
        "afford/verification/result",
        [&](const afford::msg::VerificationResult& r) {
          std::lock_guard lock(m);
          seen.results.push_back(r);
          cv.notify_all();
        },
        afford::Qos::events());
    auto s2 = node.subscribe<afford::msg::StatechartTransition>(
        "afford/statechart/transitions",
        [&](const afford::msg::StatechartTransition& t) {
          std::lock_guard lock(m);
          seen.transitions.push_back(t.source() + "->" + t.target());
          cv.notify_all();
        },
        afford::Qos::events());
    auto s3 = node.subscribe<afford::msg::RobotState>(
        "afford/robot/state",
        [&](const afford::msg::RobotState& s) {
          for (const auto& e : s.end_effectors())
            if (e.name() == "right_hand") {
              std::lock_guard lock(m);
              seen.tcp = afford::msg::from_msg(e.X_WE()).translation();
            }
        },
        afford::Qos::sensor(10));

    Child robot({bin("afford-sim-robot"), "--set", "stance=[0.9, 0, 0]"});
    auto contact = std::make_unique<Child>(
        std::vector<std::string>{bin("afford-sim-contact"), "--set", "scene=" + kScene});
    Child ik({bin("afford-ik")});
    Child affordances({bin("afford-affordances"), "--set", "maps=[" + map_ + "]"});
    Child perception({bin("afford-perception")});
    Child camera({bin("afford-sim-camera"), "--set", "scene=" + kScene, "--set",
                  "camera=robot_head", "--set", "rate_hz=1"});
    // A loaded CI machine (2 cores, tests in parallel) delays the 100 Hz wrench by more than the
    // default 0.1 s now and then; 0.5 s still finds the dead source of the second test at once.
    // A slow force ramp (2 N/s: ~7 s from contact to f_min) so that the stop, sent by a new process
    // that first discovers the chart (10 ms typically, 2.6 s at worst), comes while pushing.
    // The IK's 2 s budget and the plan state's 5 s are real-time defaults: with both cores busy
    // (stress-ng --cpu 2 beside the suite) a pre-contact solve ran past 2 s and the try ended
    // "IK failed" before any push. These tests are about the stop and the dead source, so the
    // planning gets 20 s per request and 150 s for its ik_attempts (3) plans of two requests.
    Child verify({bin("afford-verify"), "--set", "wrench_topic=afford/sim/ft/applied_wrench",
                  "--set", "wrench_timeout=0.5", "--set", "ik_time_budget=20", "--set",
                  "data=[push_rate_nps=2, push_timeout_s=30, plan_timeout_s=150]"});
    // As a user would: ask for every reachable lean/support hypothesis, wait for two results.
    // (--wait: until afford-verify has hypotheses, robot state, wrench and IK: the whole pipeline
    // starts meanwhile, slow under load.)
    Child ask({bin("afford"), "verify", "--count", "2", "--wait", "240", "--timeout", "300"});

    const auto logs = [&] {
      return "verify:\n" + verify.stdout_text() + verify.stderr_text() + "\nask:\n" +
             ask.stdout_text() + ask.stderr_text();
    };
    {
      std::unique_lock lock(m);
      ASSERT_TRUE(cv.wait_for(lock, afford::testing::scaled(240s),  // a plan retried under load
                              [&] {
                                return std::count(seen.transitions.begin(), seen.transitions.end(),
                                                  "approach->push") > 0;
                              }))
          << "no push\n"
          << logs();
    }
    if (fault == Fault::operator_stop) {
      const auto r = afford::testing::run({bin("afford"), "statechart", "send", "stop"}, 20s);
      ASSERT_EQ(r.exit_code, 0) << r.err;
    } else {
      contact->signal(SIGKILL);  // the wrench source dies mid-push
    }
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, afford::testing::scaled(60s), [&] {
      return !seen.results.empty() && seen.results.back().decision() == "aborted";
    })) << logs();
    const auto aborted = seen.results.back();
    EXPECT_EQ(aborted.reason(), fault == Fault::operator_stop ? "operator stop" : "wrench stale")
        << logs();
    // Retracted: the hand is behind the point it touched, along the approach.
    const Eigen::Vector3d touched = afford::msg::from_msg(aborted.p_W_contact());
    const Eigen::Vector3d approach = afford::msg::from_msg(aborted.approach_W());
    EXPECT_GT(touched.norm(), 0.0) << "it had touched";
    EXPECT_LT((seen.tcp - touched).dot(approach), -0.01) << "the hand is not back off the surface";
    // The abort is the transition of the compound state "trying", whatever state was active in it.
    EXPECT_GE(std::count(seen.transitions.begin(), seen.transitions.end(), "trying->retract"), 1);
    lock.unlock();
    EXPECT_EQ(ask.wait(60s), 0) << "afford verify saw both results\n" << logs();
    EXPECT_NE(ask.stdout_text().find("aborted"), std::string::npos) << ask.stdout_text();
    // The result can be read like any topic.
    std::printf("%s", ask.stdout_text().c_str());
  }

  static std::string map_;
};
std::string VerifyProcess::map_;

TEST_F(VerifyProcess, OperatorStopWhilePushingRetracts) {
  run(Fault::operator_stop);
}

TEST_F(VerifyProcess, DeadWrenchSourceWhilePushingRetracts) {
  run(Fault::wrench_source_dies);
}

// `afford verify` says what afford-verify waits for and gives up, naming it (it waited silently for
// up to 600 s). Here everything is there but the IK service.
TEST(VerifyInputs, AMissingIkServiceIsNamedAndVerifyExits) {
  afford::Node node(afford::Node::Options{"verify-inputs-test", std::nullopt, std::nullopt});
  std::mutex m;
  std::optional<afford::msg::VerificationInputs> last;
  auto sub = node.subscribe<afford::msg::VerificationInputs>(
      "afford/verification/inputs",
      [&](const afford::msg::VerificationInputs& x) {
        std::lock_guard lock(m);
        last = x;
      },
      afford::Qos::state());
  auto hypotheses = node.publish<afford::msg::AffordanceHypotheses>("afford/affordances/hypotheses",
                                                                    afford::Qos::events(50));
  Child robot({bin("afford-sim-robot"), "--set", "stance=[0.9, 0, 0]"});
  Child contact({bin("afford-sim-contact"), "--set", "scene=" + kScene});
  Child verify({bin("afford-verify"), "--set", "wrench_topic=afford/sim/ft/applied_wrench", "--set",
                "wrench_timeout=5"});
  // The test is the hypotheses' source (an empty message); the rest comes from the simulators.
  const auto ready = [&](const std::string& name) {
    std::lock_guard lock(m);
    if (!last) return false;
    for (const auto& i : last->inputs())
      if (i.name() == name) return i.ready();
    return false;
  };
  ASSERT_TRUE(afford::testing::eventually(
      [&] {
        afford::msg::AffordanceHypotheses h;
        h.header().seq(1);
        hypotheses.publish(h);
        return ready("hypotheses") && ready("robot state") && ready("wrench");
      },
      60s))
      << verify.stderr_text();
  EXPECT_FALSE(ready("IK service"));
  const auto r = afford::testing::run({bin("afford"), "verify", "--wait", "3"}, 60s);
  EXPECT_EQ(r.exit_code, 69) << r.out << r.err;
  EXPECT_NE(r.err.find("afford-verify waits for IK service (afford/ik/solve: no server)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("cannot try a hypothesis after 3 s"), std::string::npos) << r.err;
  for (const char* ok :
       {"ok       hypotheses", "ok       robot state", "ok       wrench", "MISSING  IK service"})
    EXPECT_NE(r.err.find(ok), std::string::npos) << ok << " in\n" << r.err;
}

}  // namespace
