// The swing-door experiment of Fig. 12 end to end: scenarios/swing-door.yaml under the scenario
// launcher, every component a process, the forces over real SocketCAN: the simulated head camera
// on the swing door -> afford-perception -> afford-affordances (a coarse right-hand stability map)
// -> afford-verify (the verification statechart) with afford-ik for the pre-contact poses,
// afford-sim-robot moving the arm, afford-sim-contact turning the hand's contact into the wrench at
// the wrist, afford-ft-sim encoding it on vcan0 as the ATI board does, afford-ft-driver reading it
// back. The locked wing is verified, the free wing rejected, the chart's transitions can be
// followed on afford/statechart/transitions, and the scenario ends with the verification. Runs
// inside the vcan VM (ctest: swing_door_vm_test, which makes the map on the host first); skips
// without CAN.
#include <net/if.h>

#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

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

TEST(SwingDoor, LockedWingVerifiedFreeWingRejectedOverCan) {
  if (!afford::hal::can::Socket::kernel_supports_can())
    GTEST_SKIP()
        << "this kernel has no SocketCAN: run through ctest's swing_door_vm_test (the vcan VM)";
  if (if_nametoindex(kBus) == 0)
    GTEST_SKIP() << "no " << kBus << " here (`ip link add vcan0 type vcan`)";
  // UDP on localhost, no shared memory: the 64 MiB segments of a dozen participants do not fit the
  // VM's /dev/shm (half of its 1 GiB).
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

  // The scenario as a user deploys it (scenarios/swing-door.yaml), with overrides for the emulator:
  // its CPUs stall at times (50-60 ms gaps seen, and a 0.305 s one while Ipopt ran in CI), so the
  // driver's and the verifier's staleness thresholds are 1 s here instead of 5 ms / 0.1 s (the
  // stale aborts themselves are tested in verify_process_test, verification_test and, for the
  // driver, ft_vcan_vm_test); 200 Hz polling (the wrench is a chart event each: at 1 kHz the
  // emulated CPUs skip half the periods anyway) leaves the IK more of them. Ipopt runs 20-600 times
  // slower there than natively (a 60-140 ms solve takes seconds; perception 0.4-1.3 s a frame
  // instead of 40 ms; the locked wing's two solves from where the free wing's try left the arm took
  // 48 s and 84 s in a CI run): the IK gets 200 s a request, the plan state 450 s, the camera
  // renders a frame every 10 s (the first one is all the verification needs).
  const std::string scenario = std::string(AFFORD_SCENARIOS_DIR) + "/swing-door.yaml";
  ASSERT_TRUE(std::filesystem::exists(scenario))
      << scenario << " is not visible here (in the vcan VM the source tree must be shared: "
      << "tools/vcan-vm/run-in-vcan-vm.sh --share SOURCE_DIR)";
  const std::string run_dir = "/tmp/afford-swing-door-" + std::to_string(::getpid());
  Child launcher({bin("afford"), "scenario",
                  "start",       scenario,
                  "--run-dir",   run_dir,
                  "--set",       "dds.transport=udp",
                  "--set",       "ft_driver.stale_after_ms=1000",
                  "--set",       "ft_driver.rate_hz=200",
                  "--set",       "ik.max_time_budget=250",
                  "--set",       "verify.ik_time_budget=200",
                  "--set",       "verify.wrench_timeout=1.0",
                  "--set",       "verify.data=[plan_timeout_s=450]",
                  "--set",       "camera.rate_hz=0.1"});

  bool launcher_ended = false;
  {
    std::unique_lock lock(m);
    // Two tries of 15-130 s each on the emulated CPUs, after perception and the IK's start; no
    // longer than the launcher lives (it ends at once on a missing or malformed file).
    const auto deadline = std::chrono::steady_clock::now() + 480s;
    while (results.size() < 2 && std::chrono::steady_clock::now() < deadline && !launcher_ended) {
      cv.wait_for(lock, 500ms);
      launcher_ended = !launcher.running();
    }
  }
  const int rc = launcher.wait(60s);
  const auto logs = [&] {
    std::string out = "--- launcher:\n" + launcher.stdout_text() + launcher.stderr_text();
    for (const auto& f : std::filesystem::recursive_directory_iterator(run_dir)) {
      if (f.path().extension() != ".log") continue;
      std::ifstream in(f.path());
      std::stringstream text;
      text << in.rdbuf();
      const auto t = text.str();
      out += "--- " + f.path().filename().string() + ":\n" +
             (t.size() > 3000 ? "..." + t.substr(t.size() - 3000) : t);
    }
    return out;
  };
  std::lock_guard lock(m);
  ASSERT_GE(results.size(), 2u) << "waited for 2 verification results on afford/verification/result"
                                << (launcher_ended ? ": the launcher ended first (exit " +
                                                         std::to_string(rc) + ")\n"
                                                   : " for 480 s\n")
                                << logs();
  EXPECT_EQ(rc, 0) << "afford-verify ends when its queue is done, and the scenario with it\n"
                   << logs();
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
