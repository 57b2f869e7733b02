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

#include <fmt/format.h>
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
// The experiment runs on emulated CPUs: ~100-180 s on an idle 2-core host, but with both host cores
// busy (stress-ng --cpu 2) perception took 12 s a frame and the first hypotheses came after 6 min.
// So the wait is bounded by progress, not by a fixed duration: it fails when neither a chart
// transition nor a verification result came for kNoProgress (the longest IK solve seen under TCG
// was 84 s idle; a loaded host stretches that several times), or after kAtMost in all.
constexpr auto kNoProgress = std::chrono::seconds(600);
constexpr auto kAtMost = std::chrono::seconds(1500);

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
  auto last_progress = std::chrono::steady_clock::now();
  auto result_sub = node.subscribe<afford::msg::VerificationResult>(
      "afford/verification/result",
      [&](const afford::msg::VerificationResult& r) {
        std::lock_guard lock(m);
        results.push_back(r);
        last_progress = std::chrono::steady_clock::now();
        cv.notify_all();
      },
      afford::Qos::events());
  auto transition_sub = node.subscribe<afford::msg::StatechartTransition>(
      "afford/statechart/transitions",
      [&](const afford::msg::StatechartTransition& t) {
        std::lock_guard lock(m);
        transitions.push_back(t.source() + "->" + t.target());
        last_progress = std::chrono::steady_clock::now();
      },
      afford::Qos::events());

  // The scenario as a user deploys it (scenarios/swing-door.yaml), with overrides for the emulator:
  // its CPUs stall at times (50-60 ms gaps seen idle, a 0.305 s one while Ipopt ran in CI, and a
  // 1.009 s one with both host cores busy under stress-ng, which aborted a try as "wrench stale"),
  // so the driver's and the verifier's staleness thresholds are 5 s here instead of 5 ms / 0.1 s
  // (5 times the worst gap seen; the stale aborts themselves are tested natively in
  // verify_process_test, verification_test and, for the driver, ft_vcan_vm_test). The wrench also
  // arrives late there (the driver's poll-to-answer latency: p99 134 ms with both host cores busy),
  // and the admittance push and the approach move on by speed x latency x contact stiffness before
  // they feel the force: at the real-time 10-20 mm/s into the simulated 20000 N/m that overshot
  // f_max (67 N of 60) under stress-ng, so the approach and the push run at 3 mm/s here (0.5 s of
  // latency then costs 30 N). 200 Hz polling
  // (the wrench is a chart event each: at 1 kHz the emulated CPUs skip half the periods anyway)
  // leaves the IK more of them. Ipopt runs 20-600 times slower there than natively (a 60-140 ms
  // solve takes seconds; perception 0.4-1.3 s a frame instead of 40 ms; the locked wing's two
  // solves from where the free wing's try left the arm took 48 s and 84 s in a CI run): the IK gets
  // 550 s a request, the plan state 1200 s (a loaded host), the camera renders a frame every 10 s
  // (the first one is all the verification needs). The motions' state timeouts (10-15 s, real-time
  // figures) are 60-120 s: with both host cores busy the free wing's approach ran past 10 s
  // ("timeout in approach").
  const std::string scenario = std::string(AFFORD_SCENARIOS_DIR) + "/swing-door.yaml";
  ASSERT_TRUE(std::filesystem::exists(scenario))
      << scenario << " is not visible here (in the vcan VM the source tree must be shared: "
      << "tools/vcan-vm/run-in-vcan-vm.sh --share SOURCE_DIR)";
  const std::string run_dir = "/tmp/afford-swing-door-" + std::to_string(::getpid());
  Child launcher({bin("afford"),
                  "scenario",
                  "start",
                  scenario,
                  "--run-dir",
                  run_dir,
                  "--set",
                  "dds.transport=udp",
                  "--set",
                  "ft_driver.stale_after_ms=5000",
                  "--set",
                  "ft_driver.rate_hz=200",
                  "--set",
                  "ik.max_time_budget=600",
                  "--set",
                  "verify.ik_time_budget=550",
                  "--set",
                  "verify.wrench_timeout=5.0",
                  "--set",
                  "verify.data=[plan_timeout_s=1200, move_timeout_s=120, "
                  "approach_timeout_s=120, push_timeout_s=60, retract_timeout_s=120, "
                  "approach_speed_mps=0.003]",
                  "--set",
                  "verify.push_speed_max=0.003",
                  "--set",
                  "camera.rate_hz=0.1"});

  // Two tries of 15-130 s each on idle emulated CPUs, after perception and the IK's start; no
  // longer than the launcher lives (it ends at once on a missing or malformed file).
  bool launcher_ended = false;
  std::string waited;
  {
    std::unique_lock lock(m);
    const auto start = std::chrono::steady_clock::now();
    while (results.size() < 2 && !launcher_ended) {
      cv.wait_for(lock, 500ms);
      launcher_ended = !launcher.running();
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > kNoProgress)
        waited =
            fmt::format("no transition or result for {} s (last transition: {})",
                        kNoProgress.count(), transitions.empty() ? "none" : transitions.back());
      else if (now - start > kAtMost)
        waited = fmt::format("{} s in all", kAtMost.count());
      if (!waited.empty()) break;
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
                                                   : ": " + waited + "\n")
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
