// Issue 24: what the tool finds on a domain must be complete, or say that it may not be; a scenario
// refuses to start beside a same-named component that runs outside it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using afford::testing::bin;
using afford::testing::Child;
using afford::testing::run;
using namespace std::chrono_literals;

constexpr int kComponents = 8;
constexpr int kCalls = 20;

// The names in `afford component list --json` output that are alive.
std::set<std::string> alive_names(const std::string& out) {
  std::set<std::string> names;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.value("liveness", "") == "alive") names.insert(j.value("name", ""));
  }
  return names;
}

// With the default wait, every call lists every live component (three calls against 5 showed 1, 3
// and 2 with a fixed 1.5 s listen).
TEST(ComponentList, EveryCallListsEveryLiveComponent) {
  std::vector<std::unique_ptr<Child>> talkers;
  std::set<std::string> expected;
  for (int i = 0; i < kComponents; ++i) {
    const auto name = "listed" + std::to_string(i);
    talkers.push_back(std::make_unique<Child>(std::vector<std::string>{
        bin("afford-example-talker"), "--name", name, "--set", "topic=test/listed"}));
    expected.insert(name);
  }
  // All up first (a bounded wait on a condition with no event).
  ASSERT_TRUE(afford::testing::eventually(
      [&] {
        const auto r = run({bin("afford"), "component", "list", "--json"}, 60s);
        return alive_names(r.out) == expected;
      },
      60s));
  for (int call = 0; call < kCalls; ++call) {
    const auto r = run({bin("afford"), "component", "list", "--json"}, 60s);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(alive_names(r.out), expected) << "call " << call << ":\n" << r.out << r.err;
    EXPECT_EQ(r.err.find("may still be joining"), std::string::npos) << r.err;
  }
}

// A component left running from an earlier shell (`afford-example-talker &`) with the name of one
// of the scenario's: the scenario refuses to start (exit 69), says which and how to avoid it, and
// starts nothing.
TEST(ScenarioStart, RefusesBesideAStrayComponentOfTheSameName) {
  Child stray({bin("afford-example-talker"), "--name", "talker", "--set", "topic=test/stray"});
  ASSERT_TRUE(afford::testing::eventually(
      [&] {
        return alive_names(run({bin("afford"), "component", "list", "--json"}, 60s).out)
            .count("talker");
      },
      60s));
  const auto dir =
      std::filesystem::temp_directory_path() / ("afford-stray-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.yaml") << "scenario: stray-test\nrun_dir: " << (dir / "runs").string()
                                << "\ncomponents:\n  - {name: talker, executable: "
                                   "afford-example-talker}\n";
  const auto r = run({bin("afford"), "scenario", "start", (dir / "s.yaml").string()}, 60s);
  EXPECT_EQ(r.exit_code, 69) << r.out << r.err;
  EXPECT_NE(r.err.find("a component named 'talker' already runs on DDS domain"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("(afford-example-talker, pid " + std::to_string(stray.pid())),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--set dds.domain=N"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("talker: started"), std::string::npos) << r.out;
  EXPECT_TRUE(stray.running()) << "the stray is left alone";
  std::filesystem::remove_all(dir);
}

// A required component that exits 78 is started once, the launcher says why it is not restarted,
// what waited for it fails, and `afford scenario start` exits 1 (swing-door ran on for ever).
TEST(ScenarioStart, AConfigurationErrorEndsTheScenarioNonZero) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("afford-exit78-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.sh") << "#!/bin/sh\necho 'rate_hz: -3 is below 0.1'\nexit 78\n";
  std::filesystem::permissions(dir / "bad.sh", std::filesystem::perms::owner_all);
  std::ofstream(dir / "s.yaml") << "scenario: exit78-test\nrun_dir: " << (dir / "runs").string()
                                << "\ncomponents:\n  - {name: bad, executable: ./bad.sh}\n"
                                   "  - {name: waiter, executable: afford-example-talker, after: "
                                   "[bad]}\n";
  const auto r = run({bin("afford"), "scenario", "start", (dir / "s.yaml").string()}, 60s);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("--- the scenario stops: 'bad' failed for good (exit status 78)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("bad: crashed: exit status 78; not restarted: a configuration error"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("rate_hz: -3 is below 0.1"), std::string::npos) << "the log tail";
  EXPECT_NE(r.out.find("waiter: can never start: bad failed"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

// `afford component describe`: a running component's parameters (as it declared them, with what
// was given), the topics it publishes and the services it serves; a mistyped name is refused with
// the nearest live one.
TEST(ComponentDescribe, NamesParametersTopicsAndServices) {
  Child ik({bin("afford-ik"), "--name", "described-ik", "--set", "budget_clock=wall"});
  Child talker({bin("afford-example-talker"), "--name", "described-talker", "--set",
                "topic=test/described"});
  const auto describe = [](const std::string& name) {
    return run({bin("afford"), "component", "describe", name, "--json"}, 60s);
  };
  ASSERT_TRUE(afford::testing::eventually(
      [&] {
        const auto r = describe("described-ik");
        return r.exit_code == 0 && r.out.find("afford/ik/solve") != std::string::npos;
      },
      60s));
  const auto j = nlohmann::json::parse(describe("described-ik").out);
  EXPECT_EQ(j["kind"], "afford-ik");
  EXPECT_EQ(j["state"], "active");
  bool clock = false;
  for (const auto& p : j["parameters"])
    if (p["name"] == "budget_clock") {
      clock = true;
      EXPECT_EQ(p["value"], "wall");
      EXPECT_FALSE(p["from_default"].get<bool>()) << "given with --set";
      EXPECT_FALSE(p["description"].get<std::string>().empty());
    }
  EXPECT_TRUE(clock) << j.dump(2);
  EXPECT_EQ(j["serves"],
            nlohmann::json::array({"afford/ik/solve", "afford/system/parameters/described-ik"}))
      << "its service, and every component's parameter service: " << j.dump(2);

  ASSERT_TRUE(afford::testing::eventually(
      [&] { return describe("described-talker").out.find("test/described") != std::string::npos; },
      60s));
  const auto t = nlohmann::json::parse(describe("described-talker").out);
  ASSERT_TRUE(t["publishes"].contains("test/described")) << t.dump(2);
  EXPECT_NE(t["publishes"]["test/described"].get<std::string>().find("Pose"), std::string::npos);
  EXPECT_EQ(t["serves"], nlohmann::json::array({"afford/system/parameters/described-talker"}));

  const auto text = run({bin("afford"), "component", "describe", "described-ik"}, 60s);
  EXPECT_NE(text.out.find("budget_clock"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("serves: afford/ik/solve"), std::string::npos) << text.out;
  const auto typo = run({bin("afford"), "component", "describe", "described-ikk"}, 60s);
  EXPECT_EQ(typo.exit_code, 69);
  EXPECT_NE(typo.err.find("did you mean 'described-ik'"), std::string::npos) << typo.err;
}

// Each component's --help lists its parameters with their defaults and checks; one that needs an
// input to set up (the camera's scene) lists them all the same and says where it stopped.
TEST(ComponentHelp, ListsParametersWithDefaultsAndChecks) {
  const auto ik = run({bin("afford-ik"), "--help"}, 60s);
  EXPECT_EQ(ik.exit_code, 0) << ik.err;
  EXPECT_NE(ik.out.find("--set"), std::string::npos) << "the options first";
  EXPECT_NE(ik.out.find("max_time_budget: double = 30, [0.01, 3600]"), std::string::npos) << ik.out;
  EXPECT_NE(ik.out.find("budget_clock: string = cpu"), std::string::npos) << ik.out;
  const auto camera = run({bin("afford-sim-camera"), "--help"}, 60s);
  EXPECT_EQ(camera.exit_code, 0) << camera.err;
  EXPECT_NE(camera.out.find("scene: string"), std::string::npos) << camera.out;
  EXPECT_NE(camera.out.find("rate_hz: double"), std::string::npos) << camera.out;
  EXPECT_NE(camera.out.find("stopped early"), std::string::npos) << camera.out;
}

}  // namespace
