// The swing-door experiment of Fig. 12 end to end, every component a process, the forces over real
// SocketCAN: the simulated head camera on the swing door -> afford-perception -> afford-affordances
// (a coarse right-hand stability map) -> afford-verify (the verification statechart) with afford-ik
// for the pre-contact poses, afford-sim-robot moving the arm, afford-sim-contact turning the hand's
// contact into the wrench at the wrist, afford-ft-sim encoding it on vcan0 as the ATI board does,
// afford-ft-driver reading it back. The locked wing is verified, the free wing rejected, and the
// chart's transitions can be followed on afford/statechart/transitions. Runs inside the vcan VM
// (ctest: swing_door_vm_test, which makes the map on the host first); skips without CAN.
#include <net/if.h>

#include <condition_variable>
#include <cstdlib>
#include <mutex>

#include <gtest/gtest.h>

#include <afford/core/node.hpp>
#include <afford/hal/can/socket.hpp>
#include <afford/msg/statechart_traits.hpp>
#include <afford/msg/verification_traits.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;

constexpr const char* kBus = "vcan0";

std::string scene() {
  return std::string(AFFORD_SCENES_DIR) + "/swing-door.yaml";
}

TEST(SwingDoor, LockedWingVerifiedFreeWingRejectedOverCan) {
  if (!afford::hal::can::Socket::kernel_supports_can())
    GTEST_SKIP()
        << "this kernel has no SocketCAN: run through ctest's swing_door_vm_test (the vcan VM)";
  if (if_nametoindex(kBus) == 0)
    GTEST_SKIP() << "no " << kBus << " here (`ip link add vcan0 type vcan`)";
  const char* map = std::getenv("AFFORD_TEST_MAP");
  ASSERT_TRUE(map && *map)
      << "AFFORD_TEST_MAP: the right hand's stability map (swing_door_vm_test makes it)";
  // UDP on localhost, no shared memory: nine processes' 64 MiB segments do not fit the VM's
  // /dev/shm (half of its 1 GiB). Children inherit the setting.
  setenv("AFFORD_TRANSPORT", "udp", 1);

  afford::Node node(afford::Node::Options{"swing-door-test", std::nullopt, std::nullopt});
  std::mutex m;
  std::condition_variable cv;
  std::vector<afford::msg::VerificationResult> results;
  std::vector<std::string> transitions;
  auto result_sub = node.subscribe<afford::msg::VerificationResult>(
      "afford/verification/result",
      [&](const afford::msg::VerificationResult& r) {
        std::lock_guard lock(m);
        results.push_back(r);
        cv.notify_all();
      },
      afford::Qos::events());
  auto transition_sub = node.subscribe<afford::msg::StatechartTransition>(
      "afford/statechart/transitions",
      [&](const afford::msg::StatechartTransition& t) {
        std::lock_guard lock(m);
        transitions.push_back(t.source() + "->" + t.target());
      },
      afford::Qos::events());

  const std::string can = std::string("interface=") + kBus;
  Child robot({bin("afford-sim-robot"), "--set", "stance=[0.9, 0, 0]"});
  Child contact({bin("afford-sim-contact"), "--set", "scene=" + scene()});
  Child board({bin("afford-ft-sim"), "--set", can, "--set", "source=topic"});
  // The emulated CPUs stall for tens of milliseconds at times (50-60 ms gaps seen with nine
  // processes): a 5 ms staleness threshold (right on a real kernel) would abort tries for pauses
  // that are the emulator's, so the driver's and the verifier's thresholds are 0.3 s here; the
  // stale aborts themselves are tested in verify_process_test and verification_test. 500 Hz
  // leaves the emulator time.
  Child driver({bin("afford-ft-driver"), "--set", can, "--set", "stale_after_ms=300", "--set",
                "rate_hz=500"});
  Child ik({bin("afford-ik")});
  Child affordances({bin("afford-affordances"), "--set", std::string("maps=[") + map + "]"});
  Child perception({bin("afford-perception")});
  Child camera({bin("afford-sim-camera"), "--set", "scene=" + scene(), "--set", "camera=robot_head",
                "--set", "rate_hz=0.5"});
  // Ipopt runs 20 to 100 times slower on the emulated CPUs than natively (a solve of 60-140 ms
  // here takes seconds there; perception: 0.4-0.8 s a frame there, 40 ms here): give the two
  // solves of a try the time.
  Child verify({bin("afford-verify"), "--set", "auto_verify=true", "--set", "exit_when_done=true",
                "--set", "ik_time_budget=60", "--set", "data=[plan_timeout_s=150]", "--set",
                "wrench_timeout=0.3"});

  {
    std::unique_lock lock(m);
    // Two tries of ~15 s each on the emulated CPUs, after perception and the IK's start.
    cv.wait_for(lock, 300s, [&] { return results.size() >= 2; });
  }
  const int rc = verify.wait(30s);
  const auto logs = [&] {
    std::string out;
    for (const auto& [name, c] :
         std::vector<std::pair<std::string, Child*>>{{"verify", &verify},
                                                     {"ik", &ik},
                                                     {"driver", &driver},
                                                     {"board", &board},
                                                     {"robot", &robot},
                                                     {"contact", &contact},
                                                     {"affordances", &affordances},
                                                     {"perception", &perception},
                                                     {"camera", &camera}}) {
      const auto text = c->stdout_text() + c->stderr_text();
      out += "--- " + name + ":\n" +
             (text.size() > 3000 ? "..." + text.substr(text.size() - 3000) : text) + "\n";
    }
    return out;
  };
  std::lock_guard lock(m);
  ASSERT_GE(results.size(), 2u) << logs();
  EXPECT_EQ(rc, 0) << "afford-verify ends when its queue is done\n" << logs();
  int locked = 0, free = 0;
  for (const auto& r : results) {
    std::printf(
        "hypothesis %u aimed at (%.2f, %.2f, %.2f): %s (%s), peak %.1f N, displacement %.2f mm, "
        "%.1f s, %zu "
        "profile points\n",
        r.hypothesis_id(), r.p_W_target().x(), r.p_W_target().y(), r.p_W_target().z(),
        r.decision().c_str(), r.reason().c_str(), r.peak_force_n(), r.displacement_m() * 1e3,
        r.duration_s(), r.profile().size());
    EXPECT_LT(r.peak_force_n(), 60.0) << "never above f_max";
    if (r.p_W_target().y() > 0.05) {  // the left wing: locked
      ++locked;
      EXPECT_EQ(r.decision(), "verified") << r.reason() << "\n" << logs();
      EXPECT_GE(r.peak_force_n(), 20.0);
      EXPECT_LE(r.displacement_m(), 0.01);
    } else if (r.p_W_target().y() < -0.05) {  // the right wing: free
      ++free;
      EXPECT_EQ(r.decision(), "rejected") << r.reason() << "\n" << logs();
    }
  }
  EXPECT_EQ(locked, 1) << logs();
  EXPECT_EQ(free, 1);
  // The experiment can be followed live: the transitions of both tries came over DDS.
  EXPECT_GE(std::count(transitions.begin(), transitions.end(), "approach->push"), 1);
  EXPECT_GE(std::count(transitions.begin(), transitions.end(), "retract->report"), 2);
}

}  // namespace
