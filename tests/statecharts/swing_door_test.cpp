// The swing-door experiment of Fig. 12 end to end: scenarios/swing-door.yaml under the scenario
// launcher, every component a process, the forces over real SocketCAN: the simulated head camera
// on the swing door -> afford-perception -> afford-affordances (a coarse right-hand stability map)
// -> afford-verify (the verification statechart) with afford-ik for the pre-contact poses,
// afford-sim-robot moving the arm, afford-sim-contact turning the hand's contact into the wrench at
// the wrist, afford-ft-sim encoding it on vcan0 as the ATI board does, afford-ft-driver reading it
// back. The robot first looks around (a head scan of 3 views) and afford-memory builds its belief;
// the locked wing is verified, the free wing rejected, the memory takes both results and keeps them
// through a second head scan, the chart's transitions can be followed on
// afford/statechart/transitions, and the scenario ends with the planner leaning on the verified
// wing only (issue 18, point 4). Then scenarios/staircase.yaml with the same wrist-sensor path
// (the board and the driver added to it): the head scan, the handrail's hold verified by touch, the
// memory's state, and Fig. 10 planned on the verified hold.
//
// Two ways to run it:
// - On a host with SocketCAN and vcan0: the scenarios on this host. Skips without CAN.
// - With AFFORD_SWING_DOOR_VM="TAP HOST_ADDRESS GUEST_CIDR" (ctest's swing_door_vm_test, for
//   kernels without AF_CAN): two robot PCs. The CAN PC is the vcan VM on the tap device TAP,
//   running the board and its driver (ft_board, ft_driver); this host is the robot PC with
//   everything else, at HOST_ADDRESS; DDS between them over the tap. Only the CAN path runs on
//   emulated CPUs, as on a robot whose wrist sensor hangs on a small CAN PC.
#include <net/if.h>

#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <afford/core/node.hpp>
#include <afford/hal/can/socket.hpp>
#include <afford/msg/memory_traits.hpp>
#include <afford/msg/statechart_traits.hpp>
#include <afford/msg/verification_traits.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using afford::testing::bin;
using afford::testing::Child;

constexpr const char* kBus = "vcan0";
// The wait is bounded by progress, not by a fixed duration: it fails when neither a chart
// transition nor a verification result came for kNoProgress, or after kAtMost in all. The
// experiment takes 60-120 s on an idle host; with both host cores busy (stress-ng --cpu 2) a plan's
// IK solves stretch several times and the emulated CAN PC's wrenches come late.
constexpr auto kNoProgress = std::chrono::seconds(300);
constexpr auto kAtMost = std::chrono::seconds(900);
// The CAN PC's launcher stops on `afford scenario stop` within its components' grace; the VM then
// powers off (seconds on emulated CPUs, more on a loaded host).
constexpr auto kCanPcStop = std::chrono::seconds(180);
// The CAN PC VM's own limit: after the test's waits, before ctest's TIMEOUT (tests/CMakeLists.txt).
constexpr const char* kCanPcVmTimeoutS = "1100";
constexpr const char* kRobotPc = "robot_pc";
// The door's opening is 1.2 m wide about y = 0 (components/sim/scenes/swing-door.yaml).
constexpr double kDoorHalfWidthM = 0.6;
constexpr double kEdgeM = 0.1;  // a palm's width: a push this near a wing's outer edge is ambiguous
constexpr const char* kCanPc = "can_pc";

// AFFORD_SWING_DOOR_VM="TAP HOST_ADDRESS GUEST_CIDR": the CAN PC is the vcan VM on TAP.
struct CanPcVm {
  std::string tap, host_address, guest_cidr;
  std::string guest_address() const { return guest_cidr.substr(0, guest_cidr.find('/')); }
};

std::optional<CanPcVm> can_pc_vm() {
  const char* v = std::getenv("AFFORD_SWING_DOOR_VM");
  if (!v || !*v) return std::nullopt;
  std::istringstream in(v);
  CanPcVm vm;
  in >> vm.tap >> vm.host_address >> vm.guest_cidr;
  if (vm.guest_cidr.find('/') == std::string::npos)
    throw std::runtime_error(fmt::format(
        "AFFORD_SWING_DOOR_VM='{}': give \"TAP HOST_ADDRESS GUEST_CIDR\" (swing_door_vm_test.sh)",
        v));
  return vm;
}

// A scenario of the loop as the test runs it, written to `out`: paths made absolute
// (${scenario_dir}: the file is written elsewhere), `adapt` applied, and with a VM two robot PCs:
// the board and its driver on the CAN PC, the rest on this host, UDP between them.
std::string loop_scenario(const std::string& file, const std::optional<CanPcVm>& vm,
                          const std::function<void(YAML::Node&)>& adapt, const fs::path& out) {
  std::ifstream in(std::string(AFFORD_SCENARIOS_DIR) + "/" + file);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  for (size_t at; (at = yaml.find("${scenario_dir}")) != std::string::npos;)
    yaml.replace(at, 15, AFFORD_SCENARIOS_DIR);
  YAML::Node root = YAML::Load(yaml);
  if (adapt) adapt(root);
  if (vm) {
    root["dds"]["transport"] = "shm,udp";
    root["hosts"][kRobotPc]["address"] = vm->host_address;
    root["hosts"][kCanPc]["address"] = vm->guest_address();
    for (auto c : root["components"]) {
      const auto name = c["name"].as<std::string>();
      c["host"] = (name == "ft_board" || name == "ft_driver") ? kCanPc : kRobotPc;
    }
  }
  fs::create_directories(out.parent_path());
  std::ofstream(out) << root;
  return out.string();
}

// The staircase's wrist sensor over CAN, as on the swing door: the simulated ATI board on vcan0
// (the contact simulation's wrench in) and the CAN driver, whose wrenches afford-verify reads,
// instead of the contact simulation's wrench straight to afford-verify (the scenario as shipped
// runs where there is no CAN: the demo).
void staircase_over_can(YAML::Node& root) {
  YAML::Node board, driver;
  board["name"] = "ft_board";
  board["executable"] = "afford-ft-sim";
  board["params"]["interface"] = kBus;
  board["params"]["source"] = "topic";
  driver["name"] = "ft_driver";
  driver["executable"] = "afford-ft-driver";
  driver["params"]["interface"] = kBus;
  for (auto c : root["components"]) {
    if (c["name"].as<std::string>() != "verify") continue;
    c["params"].remove("wrench_topic");
    c["after"].push_back("ft_driver");
  }
  root["components"].push_back(board);
  root["components"].push_back(driver);
}

// The overrides for a CAN path on emulated CPUs: they stall at times (50-60 ms gaps seen idle, a
// 1.009 s one with both host cores busy under stress-ng), so the driver's and the verifier's
// staleness thresholds are 5 s instead of 5 ms / 0.1 s (5 times the worst gap seen; the stale
// aborts themselves are tested natively in verify_process_test, verification_test and, for the
// driver, ft_vcan_vm_test). The wrench also arrives late (the driver's poll-to-answer latency: p99
// 134 ms with both host cores busy), and the admittance push and the approach move on by speed x
// latency x contact stiffness before they feel the force: at the real-time 10-20 mm/s into the
// simulated 20000 N/m that overshot f_max (67 N of 60) under stress-ng, so the approach and the
// push run at 3 mm/s (0.5 s of latency then costs 30 N), and the motions' state timeouts (10-15 s,
// real-time figures) are 60-120 s. 200 Hz polling: at 1 kHz the emulated CPUs skip half the periods
// anyway. A loaded host stretches the plans' IK solves (0.1-0.4 s idle) several times: plans get
// 120 s.
// The state timeouts stretch with the build's time scale like every wait of the tests: in a
// sanitized build the IK's budgets grow 4x (ik::effective_budget_s), and a plan of 120 s ran out.
std::vector<std::string> overrides() {
  const int k = static_cast<int>(afford::testing::time_scale());
  const std::vector<std::string> sets{
      "ft_driver.stale_after_ms=5000",
      "ft_driver.rate_hz=200",
      "ik.max_time_budget=60",
      "verify.ik_time_budget=30",
      "verify.wrench_timeout=5.0",
      fmt::format("verify.data=[plan_timeout_s={}, move_timeout_s={}, approach_timeout_s={}, "
                  "push_timeout_s={}, retract_timeout_s={}, approach_speed_mps=0.003]",
                  120 * k, 120 * k, 120 * k, 60 * k, 120 * k),
      "verify.push_speed_max=0.003"};
  std::vector<std::string> out;
  for (const auto& s : sets) out.insert(out.end(), {"--set", s});
  return out;
}

std::vector<std::string> launcher_argv(const std::string& scenario, const std::string& run_dir,
                                       const std::optional<std::string>& host) {
  std::vector<std::string> argv{bin("afford"), "scenario", "start", scenario, "--run-dir", run_dir};
  if (host) argv.insert(argv.end(), {"--host", *host});
  const auto o = overrides();
  argv.insert(argv.end(), o.begin(), o.end());
  return argv;
}

// The CAN PC: its launcher inside the vcan VM, on this test's DDS domain (the guest's environment
// is empty), the source tree shared for the scenario's files, the build folder for the binaries.
std::unique_ptr<Child> start_can_pc(const CanPcVm& vm, const std::string& scenario,
                                    const std::string& run_dir) {
  const fs::path build = fs::path(bin("afford")).parent_path().parent_path();
  std::vector<std::string> argv{
      "bash",        std::string(AFFORD_SOURCE_DIR) + "/tools/vcan-vm/run-in-vcan-vm.sh",
      "--share",     AFFORD_SOURCE_DIR,
      "--net",       vm.tap,
      vm.guest_cidr, build.string(),
      "env",         fmt::format("AFFORD_DOMAIN={}", afford::testing::claim_domain())};
  const auto launcher = launcher_argv(scenario, run_dir, std::string(kCanPc));
  argv.insert(argv.end(), launcher.begin(), launcher.end());
  return std::make_unique<Child>(
      argv, std::map<std::string, std::string>{{"VCAN_VM_TIMEOUT", kCanPcVmTimeoutS}});
}

std::string tail_of(const fs::path& file, size_t n) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const auto t = text.str();
  return t.size() > n ? "..." + t.substr(t.size() - n) : t;
}

// The memory's last belief: the lean of the right hand on each wing, as touch said, kept through
// the second head scan; the planner's result: leaning on the verified (locked) wing.
void expect_belief_and_plan(const std::optional<afford::msg::Belief>& belief,
                            uint64_t frames_at_results, const nlohmann::json& j,
                            const std::string& logs) {
  ASSERT_TRUE(belief) << "no belief from afford-memory\n" << logs;
  EXPECT_GE(belief->frames(), frames_at_results + 3) << "the second head scan fused no frames";
  std::map<uint32_t, double> y_of_surface;
  for (const auto& p : belief->primitives())
    y_of_surface[p.id()] = p.primitive().pose().position().y();
  std::optional<uint32_t> verified_id;
  int verified = 0, rejected = 0;
  for (const auto& h : belief->hypotheses()) {
    if (h.hypothesis().affordance() != "lean" || h.hypothesis().end_effector() != "right_hand")
      continue;
    const double y = y_of_surface[h.primitive_id()];
    if (std::abs(y) > kDoorHalfWidthM - kEdgeM) continue;  // a wall beside the door
    std::printf("belief: hypothesis %u (lean right_hand on the surface at y %.2f): %s, seen %u\n",
                h.id(), y, h.verification().c_str(), h.observations());
    if (h.verification() == "verified") {
      ++verified;
      verified_id = h.id();
      EXPECT_GT(y, 0.05) << "the locked (left) wing is the verified one";
    } else if (h.verification() == "rejected") {
      ++rejected;
      EXPECT_LT(y, -0.05) << "the free (right) wing is the rejected one";
    }
  }
  EXPECT_EQ(verified, 1) << "the locked wing";
  EXPECT_EQ(rejected, 1) << "the free wing";
  ASSERT_EQ(j.value("goals", nlohmann::json::array()).size(), 1u) << j.dump(2);
  const auto& g = j["goals"][0];
  std::printf("plan '%s': %s\n", g["name"].get<std::string>().c_str(),
              g["status"].get<std::string>().c_str());
  EXPECT_EQ(g["status"], "solved") << g.dump(2);
  ASSERT_TRUE(g.contains("targets") && verified_id) << g.dump(2);
  EXPECT_EQ(g["targets"][0]["hypothesis"], *verified_id) << "the plan leans on the verified wing";
}

// What a run of a loop scenario left: what came over DDS while it ran, the launchers' exit
// statuses, the run folder and the logs (for the failure messages).
struct LoopRun {
  std::vector<afford::msg::VerificationResult> results;
  std::vector<std::string> transitions;
  std::optional<afford::msg::Belief> belief;
  uint64_t frames_at_results = 0;  // the belief's frames when it took the last result
  int rc = 0, can_pc_rc = 0;
  fs::path run_dir;
  std::string logs, waited;  // waited: why the wait for the results ended early ("" if it did not)
};

// Whether this host can run a loop over CAN (a test skips where not): vcan0 here, or the VM.
std::optional<std::string> why_no_can(const std::optional<CanPcVm>& vm) {
  if (!vm && !afford::hal::can::Socket::kernel_supports_can())
    return "this kernel has no SocketCAN: run through ctest's swing_door_vm_test (the vcan VM)";
  if (!vm && if_nametoindex(kBus) == 0)
    return fmt::format("no {} here (`ip link add vcan0 type vcan`)", kBus);
  return std::nullopt;
}

// Runs the scenario `file` (adapted) under the launcher until `wanted` verification results came
// (bounded by progress) and the robot PC's launcher ended; the CAN PC's stopped over DDS.
LoopRun run_loop(const std::string& name, const std::string& file,
                 const std::function<void(YAML::Node&)>& adapt, size_t wanted,
                 const std::optional<CanPcVm>& vm) {
  afford::Node node(afford::Node::Options{name + "-test", std::nullopt, std::nullopt});
  std::mutex m;
  std::condition_variable cv;
  LoopRun run;
  auto last_progress = std::chrono::steady_clock::now();
  auto result_sub = node.subscribe<afford::msg::VerificationResult>(
      "afford/verification/result",
      [&](const afford::msg::VerificationResult& r) {
        std::lock_guard lock(m);
        run.results.push_back(r);
        last_progress = std::chrono::steady_clock::now();
        cv.notify_all();
      },
      afford::Qos::events());
  auto belief_sub = node.subscribe<afford::msg::Belief>(
      "afford/memory/belief",
      [&](const afford::msg::Belief& b) {
        std::lock_guard lock(m);
        if (!run.belief || b.results() > run.belief->results()) run.frames_at_results = b.frames();
        run.belief = b;
      },
      afford::Qos::state());
  auto transition_sub = node.subscribe<afford::msg::StatechartTransition>(
      "afford/statechart/transitions",
      [&](const afford::msg::StatechartTransition& t) {
        std::lock_guard lock(m);
        run.transitions.push_back(t.source() + "->" + t.target());
        last_progress = std::chrono::steady_clock::now();
      },
      afford::Qos::events());

  // The scenario as a user deploys it, on one host or two PCs; the run folders in the build
  // folder, which the VM shares (its /tmp is its own).
  const fs::path build = fs::path(bin("afford")).parent_path().parent_path();
  run.run_dir = build / "test-runs" / (name + "-" + std::to_string(::getpid()));
  const auto scenario = loop_scenario(file, vm, adapt, run.run_dir / (name + ".yaml"));
  std::unique_ptr<Child> can_pc;
  if (vm) can_pc = start_can_pc(*vm, scenario, (run.run_dir / kCanPc).string());
  Child launcher(launcher_argv(scenario, (run.run_dir / kRobotPc).string(),
                               vm ? std::optional<std::string>(kRobotPc) : std::nullopt));

  // The tries, after perception and the IK's start; no longer than the launchers live (they end at
  // once on a missing or malformed file).
  {
    std::unique_lock lock(m);
    const auto start = std::chrono::steady_clock::now();
    while (run.results.size() < wanted && launcher.running() && (!can_pc || can_pc->running())) {
      cv.wait_for(lock, 500ms);
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > kNoProgress)
        run.waited = fmt::format("no transition or result for {} s (last transition: {})",
                                 kNoProgress.count(),
                                 run.transitions.empty() ? "none" : run.transitions.back());
      else if (now - start > kAtMost)
        run.waited = fmt::format("{} s in all", kAtMost.count());
      if (!run.waited.empty()) break;
    }
  }
  // The robot PC's launcher ends with the planner; not when the CAN PC ended first.
  // After the results: the head scan and the plan (seconds; minutes on a loaded host).
  run.rc = (can_pc && !can_pc->running()) ? launcher.stop() : launcher.wait(kNoProgress);
  if (can_pc) {
    // The scenario ended on this PC with the planner; the CAN PC's launcher is stopped over
    // DDS, as `afford scenario stop --host` does on a robot.
    afford::testing::run(
        {bin("afford"), "scenario", "stop", scenario, "--host", kCanPc, "--wait", "10"}, 60s);
    run.can_pc_rc = can_pc->wait(kCanPcStop);
  }
  run.logs = "--- launcher:\n" + launcher.stdout_text() + launcher.stderr_text();
  if (can_pc)
    run.logs += "--- the CAN PC (vcan VM):\n" + can_pc->stdout_text() + can_pc->stderr_text();
  if (fs::exists(run.run_dir))
    for (const auto& f : fs::recursive_directory_iterator(run.run_dir))
      if (f.path().extension() == ".log")
        run.logs += "--- " + f.path().filename().string() + ":\n" + tail_of(f.path(), 3000);
  std::lock_guard lock(m);  // the subscriptions end with this scope
  return run;
}

// A passed run's folder goes, unless AFFORD_KEEP_RUNS is set (a failed one is always kept).
void remove_unless_kept(const fs::path& run_dir) {
  if (std::getenv("AFFORD_KEEP_RUNS")) return;
  std::error_code ec;
  fs::remove_all(run_dir, ec);
}

void print(const afford::msg::VerificationResult& r) {
  std::printf(
      "hypothesis %u aimed at (%.2f, %.2f, %.2f): %s (%s), peak %.1f N, displacement %.2f mm, "
      "%.1f s, %zu profile points\n",
      r.hypothesis_id(), r.p_W_target().x(), r.p_W_target().y(), r.p_W_target().z(),
      r.decision().c_str(), r.reason().c_str(), r.peak_force_n(), r.displacement_m() * 1e3,
      r.duration_s(), r.profile().size());
}

// The launchers' ends and the results' count, the same for every loop.
void expect_ran(const LoopRun& run, size_t wanted) {
  ASSERT_GE(run.results.size(), wanted)
      << "waited for " << wanted << " verification results on afford/verification/result: "
      << (run.waited.empty() ? fmt::format("a launcher ended first (exit {}, the CAN PC's {})",
                                           run.rc, run.can_pc_rc)
                             : run.waited)
      << "\n"
      << run.logs;
  EXPECT_EQ(run.rc, 0) << "the scenario ends with the planner\n" << run.logs;
  EXPECT_EQ(run.can_pc_rc, 0) << "the CAN PC's launcher, stopped over DDS\n" << run.logs;
  for (const auto& r : run.results) {
    print(r);
    EXPECT_LT(r.peak_force_n(), 60.0) << "never above f_max";
  }
  // The experiment can be followed live: the transitions of the tries came over DDS.
  EXPECT_GE(std::count(run.transitions.begin(), run.transitions.end(), "approach->push"), 1);
  EXPECT_GE(std::count(run.transitions.begin(), run.transitions.end(), "retract->report"),
            static_cast<long>(wanted));
}

nlohmann::json planner_result(const LoopRun& run) {
  for (const auto& f : fs::recursive_directory_iterator(run.run_dir))
    if (f.path().filename() == "planner-result.json") {
      std::ifstream in(f.path());
      return nlohmann::json::parse(in);
    }
  ADD_FAILURE() << "no planner-result.json under " << run.run_dir << "\n" << run.logs;
  return nlohmann::json::object();
}

TEST(SwingDoor, LockedWingVerifiedFreeWingRejectedOverCan) {
  const auto vm = can_pc_vm();
  if (const auto why = why_no_can(vm)) GTEST_SKIP() << *why;
  const auto run = run_loop("swing-door", "swing-door.yaml", {}, 2, vm);
  expect_ran(run, 2);
  if (HasFatalFailure()) return;
  int locked = 0, free = 0;
  for (const auto& r : run.results) {
    const double y = r.p_W_target().y();
    if (std::abs(y) > kDoorHalfWidthM - kEdgeM) {
      // Beside the door (the wall, if the scan saw it) or at a wing's outer edge, where the palm
      // touches wing and wall: no claim.
    } else if (y > 0.05) {  // the left wing: locked
      ++locked;
      EXPECT_EQ(r.decision(), "verified") << r.reason() << "\n" << run.logs;
      EXPECT_GE(r.peak_force_n(), 20.0);
      EXPECT_LE(r.displacement_m(), 0.01);
    } else if (y < -0.05) {  // the right wing: free
      ++free;
      EXPECT_EQ(r.decision(), "rejected") << r.reason() << "\n" << run.logs;
    }
  }
  EXPECT_EQ(locked, 1) << run.logs;
  EXPECT_EQ(free, 1);
  expect_belief_and_plan(run.belief, run.frames_at_results, planner_result(run), run.logs);
  if (HasFailure()) return;
  remove_unless_kept(run.run_dir);
}

// The staircase loop with the wrist sensor on CAN: the hold of the right handrail verified by
// touch (the palm pressing on it from above), the memory's state, and Fig. 10's two
// configurations planned on the verified hold.
TEST(Staircase, HandrailHoldVerifiedOverCanThenFig10OnIt) {
  const auto vm = can_pc_vm();
  if (const auto why = why_no_can(vm)) GTEST_SKIP() << *why;
  const auto run = run_loop("staircase", "staircase.yaml", staircase_over_can, 1, vm);
  expect_ran(run, 1);
  if (HasFatalFailure()) return;
  const auto& r = run.results[0];
  EXPECT_EQ(r.affordance(), "hold");
  EXPECT_EQ(r.decision(), "verified") << r.reason() << "\n" << run.logs;
  EXPECT_GE(r.peak_force_n(), 20.0);
  EXPECT_LE(r.displacement_m(), 0.01);
  EXPECT_NEAR(r.p_W_target().y(), -0.45, 0.03) << "the right handrail (y = -0.45)";
  EXPECT_LT(r.approach_W().z(), -0.8) << "pressed from above";
  ASSERT_TRUE(run.belief);
  bool in_belief = false;
  for (const auto& h : run.belief->hypotheses())
    if (h.id() == r.hypothesis_id()) in_belief = h.verification() == "verified";
  EXPECT_TRUE(in_belief) << "the memory holds the hold as verified";
  const auto j = planner_result(run);
  ASSERT_EQ(j.value("goals", nlohmann::json::array()).size(), 2u) << j.dump(2);
  for (const auto& g : j["goals"]) {
    std::printf("plan '%s': %s\n", g["name"].get<std::string>().c_str(),
                g["status"].get<std::string>().c_str());
    EXPECT_EQ(g["status"], "solved") << g.dump(2);
    ASSERT_TRUE(g.contains("targets")) << g.dump(2);
    EXPECT_EQ(g["targets"][0]["hypothesis"], r.hypothesis_id()) << "on the verified hold";
  }
  if (HasFailure()) return;
  remove_unless_kept(run.run_dir);
}

}  // namespace
