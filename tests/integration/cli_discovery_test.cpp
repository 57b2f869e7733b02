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

}  // namespace
