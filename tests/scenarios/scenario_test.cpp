// Scenario files: what a good one becomes (start order, parameters, environment per host) and
// every malformed one refused with the line at fault, before anything starts.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <afford/scenario/scenario.hpp>
#include <afford/scenario/supervisor.hpp>
#include <afford/scenario/systemd.hpp>

#include "test_support.hpp"

namespace {

namespace sn = afford::scenario;
using afford::testing::expect_throw_with;

const std::string kBin = AFFORD_BIN_DIR;

std::string file(const std::string& text) {
  return afford::testing::write_temp_file(text, ".yaml");
}

TEST(Scenario, StartOrderParametersAndEnvironment) {
  const auto f = file(R"(scenario: demo
description: two PCs
dds: {domain: 17, transport: "shm,udp"}
hosts:
  pc1: {address: 10.20.0.1}
  pc2: {address: 10.20.0.2}
components:
  - name: listener
    executable: afford-example-listener
    host: pc2
    after: [talker]
    params: {rate_hz: 5, names: [a, b]}
    env: {AFFORD_LOG_LEVEL: debug}
  - name: talker
    executable: afford-example-talker
    host: pc1
    restart: always
    max_restarts: 2
    backoff_s: [0.1, 1.0]
)");
  const auto s = sn::Scenario::load(f, kBin);
  EXPECT_EQ(s.name, "demo");
  ASSERT_EQ(s.components.size(), 2u);
  EXPECT_EQ(s.components[0].name, "talker") << "what is waited for starts first";
  EXPECT_EQ(s.components[1].name, "listener");
  EXPECT_EQ(s.components[0].path, kBin + "/afford-example-talker");
  EXPECT_EQ(s.components[0].restart, sn::Restart::always);
  EXPECT_EQ(s.components[0].max_restarts, 2);
  EXPECT_EQ(s.components[0].backoff_initial, std::chrono::milliseconds(100));
  const auto argv = s.components[1].argv();
  EXPECT_EQ(argv[1], "--name");
  EXPECT_EQ(argv[2], "listener");
  EXPECT_NE(std::find(argv.begin(), argv.end(), "names=[a, b]"), argv.end())
      << "lists keep their YAML form";
  EXPECT_NE(std::find(argv.begin(), argv.end(), "rate_hz=5"), argv.end());
  ASSERT_EQ(s.on_host("pc1").size(), 1u);
  const auto env = s.environment(s.components[1]);
  EXPECT_EQ(env.at("AFFORD_DOMAIN"), "17");
  EXPECT_EQ(env.at("AFFORD_INTERFACES"), "10.20.0.2,127.0.0.1");
  EXPECT_EQ(env.at("AFFORD_PEERS"), "10.20.0.1,10.20.0.2");
  EXPECT_EQ(env.at("AFFORD_LOG_LEVEL"), "debug");
}

// A task is a command line (its args) unless it has parameters: then it is an afford component
// run to completion, and takes its name, parameters file and --set overrides like any component.
TEST(Scenario, ATaskWithParametersTakesThemAsAComponentDoes) {
  auto s = sn::Scenario::load(file(R"(scenario: tasks
components:
  - {name: tool, executable: afford, task: true, args: [robot, look, "--view=0,0.8"]}
  - {name: run_once, executable: afford-verify, task: true, params: {exit_when_done: true}}
)"),
                              kBin);
  s.apply_overrides({"run_once.wrench_timeout=5.0"});
  const auto tool = s.components[0].argv();
  EXPECT_EQ(std::vector<std::string>(tool.begin() + 1, tool.end()),
            (std::vector<std::string>{"robot", "look", "--view=0,0.8"}));
  const auto once = s.components[1].argv();
  EXPECT_EQ(once[1], "--name");
  EXPECT_EQ(once[2], "run_once");
  EXPECT_NE(std::find(once.begin(), once.end(), "exit_when_done=true"), once.end());
  EXPECT_NE(std::find(once.begin(), once.end(), "wrench_timeout=5.0"), once.end())
      << "a --set override reaches the task";
}

// Issue 20: a record block becomes an `afford record` of its topics; optional, never restarted.
TEST(Scenario, ARecordBlockRecordsItsTopics) {
  const auto f = file(R"(scenario: demo
components:
  - {name: talker, executable: afford-example-talker}
record:
  topics: [afford/ft/wrench, afford/statechart/transitions]
  exclude: "debug$"
  folder: "${scenario_dir}/runs"
)");
  const auto s = sn::Scenario::load(f, kBin);
  const sn::Component* r = s.find("record");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->path, kBin + "/afford");
  EXPECT_FALSE(r->required);
  EXPECT_TRUE(r->task);
  EXPECT_EQ(r->restart, sn::Restart::never);
  EXPECT_EQ(r->line, 5);  // the block's first entry
  const auto argv = r->argv();
  const std::string dir = std::filesystem::path(f).parent_path().string();
  EXPECT_EQ(argv, (std::vector<std::string>{kBin + "/afford", "record", "afford/ft/wrench",
                                            "afford/statechart/transitions", "--exclude", "debug$",
                                            "--folder", dir + "/runs"}));
}

TEST(Scenario, SingleHostStaysOnLoopback) {
  const auto s = sn::Scenario::load(
      file("scenario: one\ncomponents:\n  - {name: t, executable: afford-example-talker}\n"), kBin);
  ASSERT_EQ(s.hosts.size(), 1u);
  EXPECT_EQ(s.components[0].host, "localhost");
  const auto env = s.environment(s.components[0]);
  EXPECT_EQ(env.count("AFFORD_PEERS"), 0u);
  EXPECT_EQ(env.count("AFFORD_INTERFACES"), 0u) << "the framework's default: 127.0.0.1 only";
}

TEST(Scenario, MalformedFilesAreRefusedWithTheLine) {
  struct Case {
    std::string text;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker, restrat: "
       "always}\n",
       {":3:", "unknown key 'restrat'"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: no-such-program-anywhere}\n",
       {":3:", "executable 'no-such-program-anywhere' not found"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker}\n  - {name: a, "
       "executable: "
       "afford-example-listener}\n",
       {":4:", "duplicate component name 'a' (also on line 3)"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker, after: [c]}\n"
       "  - {name: b, executable: afford-example-talker, after: [a]}\n"
       "  - {name: c, executable: afford-example-talker, after: [b]}\n",
       {"dependency cycle: a -> c -> b -> a"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker, after: [zz]}\n",
       {":3:", "waits for unknown 'zz'"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker, host: pc9}\n",
       {"no host 'pc9'"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker, restart: "
       "sometimes}\n",
       {":3:", "restart must be never, on-failure or always"}},
      {"scenario: x\ndds: {domain: 300}\ncomponents:\n  - {name: a, executable: "
       "afford-example-talker}\n",
       {":2:", "dds.domain must be 0..232"}},
      {"scenario: x\nhosts:\n  pc1: {address: 10.0.0.1}\n  pc2: {}\ncomponents:\n  - {name: a, "
       "executable: "
       "afford-example-talker}\n",
       {"give every host an address, or none"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker, backoff_s: "
       "[1e-9, 1e-9]}\n",
       {":3:", "backoff_s must be [initial, max] with 0.1 <= initial <= max <= 3600 s"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker, max_restarts: "
       "1e308}\n",
       {":3:", "max_restarts must be a whole number from 0 to 1000"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker}\n"
       "components: []\n",
       {":4:", "duplicate key 'components'"}},
      {"scenario: x\ncomponents: [\n", {":", "malformed YAML"}},
      {"scenario: x\ncomponents: []\n", {"needs a list of components"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker}\n"
       "record: {topics: [a/b], folders: x}\n",
       {":4:", "unknown key 'folders'"}},
      {"scenario: x\ncomponents:\n  - {name: a, executable: afford-example-talker}\n"
       "record: {exclude: x}\n",
       {":4:", "record needs topics: [...] or all: true"}},
      {"scenario: x\ncomponents:\n  - {name: record, executable: afford-example-talker}\n"
       "record: {all: true}\n",
       {":4:", "a component is named 'record' already (line 3)"}},
  };
  for (const auto& c : cases) {
    const auto f = file(c.text);
    auto parts = c.message;
    parts.push_back(f);
    try {
      sn::Scenario::load(f, kBin);
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const sn::ScenarioError& e) {
      for (const auto& p : parts)
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
  expect_throw_with<sn::ScenarioError>([] { sn::Scenario::load("/nonexistent.yaml", kBin); },
                                       {"cannot read scenario '/nonexistent.yaml'"});
}

// A component that waits for a peer which never sends a heartbeat says so every
// kWaitNotePeriod (it waited silently, for ever); nothing is started meanwhile.
TEST(Supervisor, AComponentThatWaitsSaysForWhat) {
  const auto f = file(
      "scenario: x\nhosts:\n  pc1: {address: 10.0.0.1}\n  pc2: {address: 10.0.0.2}\n"
      "components:\n  - {name: b, executable: afford-example-talker, host: pc2}\n"
      "  - {name: a, executable: afford-example-talker, host: pc1, after: [b]}\n");
  const auto s = sn::Scenario::load(f, kBin);
  std::vector<std::string> lines;
  sn::Supervisor::Options o;
  o.host = "pc1";
  o.log_dir = (std::filesystem::temp_directory_path() / "afford-supervisor-wait-test").string();
  o.up = [](const std::string&) { return false; };
  o.report = [&](const std::string& l) { lines.push_back(l); };
  sn::Supervisor sup(s, o);
  const auto t0 = sn::Supervisor::Clock::time_point{};
  sup.poll(t0);
  sup.poll(t0 + sn::Supervisor::kWaitNotePeriod / 2);
  EXPECT_TRUE(lines.empty()) << lines.front();
  sup.poll(t0 + sn::Supervisor::kWaitNotePeriod);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "a: waits for b (no heartbeat yet)");
  EXPECT_EQ(sup.status()[0].state, sn::Supervisor::State::waiting);
  std::filesystem::remove_all(o.log_dir);
}

// A folder with a scenario file and shell scripts as its components' executables.
struct ScriptScenario {
  std::filesystem::path dir;
  explicit ScriptScenario(const std::string& tag)
      : dir(std::filesystem::temp_directory_path() /
            ("afford-supervisor-" + tag + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~ScriptScenario() { std::filesystem::remove_all(dir); }
  void script(const std::string& name, const std::string& body) const {
    std::ofstream(dir / name) << "#!/bin/sh\n" << body;
    std::filesystem::permissions(dir / name, std::filesystem::perms::owner_all);
  }
  sn::Scenario load(const std::string& yaml) const {
    std::ofstream(dir / "s.yaml") << yaml;
    return sn::Scenario::load((dir / "s.yaml").string(), kBin);
  }
  sn::Supervisor::Options options(std::vector<std::string>& lines) const {
    sn::Supervisor::Options o;
    o.host = "localhost";
    o.log_dir = (dir / "logs").string();
    o.up = [](const std::string&) { return false; };
    o.report = [&lines](const std::string& l) { lines.push_back(l); };
    return o;
  }
};

// Polls the supervisor (real children) until pred holds; bounded.
bool poll_until(sn::Supervisor& sup, const std::function<bool()>& pred) {
  return afford::testing::eventually(
      [&] {
        sup.poll(sn::Supervisor::Clock::now());
        return pred();
      },
      std::chrono::seconds(20));
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// Exit 78 (a configuration error) is not restarted: a restart cannot fix it. The component is
// required (the default), so the scenario stops, and what waits for it fails at once (it waited
// for ever: swing-door's verifier on a driver that had given up).
TEST(Supervisor, AConfigurationErrorIsNotRestartedAndEndsTheScenario) {
  const ScriptScenario f("exit78");
  f.script("bad.sh", "echo 'rate_hz: -3 is below 0.1'\nexit 78\n");
  const auto s = f.load(
      "scenario: x\ncomponents:\n  - {name: bad, executable: ./bad.sh, restart: always}\n"
      "  - {name: waiter, executable: afford-example-talker, after: [bad]}\n");
  std::vector<std::string> lines;
  sn::Supervisor sup(s, f.options(lines));
  ASSERT_TRUE(poll_until(sup, [&] { return sup.scenario_over(); })) << joined(lines);
  EXPECT_EQ(sup.status()[0].state, sn::Supervisor::State::failed);
  EXPECT_EQ(sup.status()[0].starts, 1) << "not restarted";
  EXPECT_EQ(sup.status()[1].state, sn::Supervisor::State::failed);
  EXPECT_EQ(sup.status()[1].starts, 0);
  EXPECT_TRUE(sup.done());
  EXPECT_NE(sup.failure().find("'bad' failed for good (exit status 78)"), std::string::npos)
      << sup.failure();
  const auto all = joined(lines);
  EXPECT_NE(all.find("bad: crashed: exit status 78; not restarted: a configuration error, which a "
                     "restart cannot fix"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("rate_hz: -3 is below 0.1"), std::string::npos) << "its log tail: " << all;
  EXPECT_NE(all.find("waiter: can never start: bad failed"), std::string::npos) << all;
}

// Usage errors (64) and "unavailable" (69: no SocketCAN on this host) are not restarted either;
// a component with required: false that fails lets the rest go on.
TEST(Supervisor, UnavailableIsNotRestartedAndAnOptionalComponentDoesNotEndTheScenario) {
  const ScriptScenario f("exit69");
  f.script("nocan.sh", "echo 'this kernel has no SocketCAN'\nexit 69\n");
  f.script("usage.sh", "exit 64\n");
  const auto s = f.load(
      "scenario: x\ncomponents:\n  - {name: ft, executable: ./nocan.sh, required: false}\n"
      "  - {name: cli, executable: ./usage.sh, required: false}\n");
  std::vector<std::string> lines;
  sn::Supervisor sup(s, f.options(lines));
  ASSERT_TRUE(poll_until(sup, [&] { return sup.done(); })) << joined(lines);
  for (const auto& st : sup.status()) {
    EXPECT_EQ(st.state, sn::Supervisor::State::failed) << st.name;
    EXPECT_EQ(st.starts, 1) << st.name << " not restarted";
  }
  EXPECT_FALSE(sup.scenario_over());
  EXPECT_TRUE(sup.failure().empty()) << sup.failure();
  const auto all = joined(lines);
  EXPECT_NE(all.find("not restarted: something it needs is unavailable on this host"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("not restarted: a usage error"), std::string::npos) << all;
}

// A crash that a restart may fix is restarted; each report shows the log of that run only (the
// appended log made every report longer than the last), and after max_restarts it gives up.
TEST(Supervisor, ACrashIsRestartedAndEachReportShowsItsOwnRun) {
  const ScriptScenario f("crash");
  f.script("crash.sh", "echo \"run of pid $$\"\nexit 1\n");
  const auto s = f.load(
      "scenario: x\ncomponents:\n  - {name: c, executable: ./crash.sh, max_restarts: 2, "
      "backoff_s: [0.1, 0.1]}\n");
  std::vector<std::string> lines;
  sn::Supervisor sup(s, f.options(lines));
  ASSERT_TRUE(poll_until(sup, [&] { return sup.done(); })) << joined(lines);
  EXPECT_EQ(sup.status()[0].starts, 3);
  EXPECT_TRUE(sup.scenario_over()) << "required by default";
  std::vector<std::string> reports;
  for (const auto& l : lines)
    if (l.rfind("c: crashed", 0) == 0) reports.push_back(l);
  ASSERT_EQ(reports.size(), 3u) << joined(lines);
  for (const auto& r : reports) {
    size_t runs = 0;
    for (size_t at = r.find("run of pid"); at != std::string::npos;
         at = r.find("run of pid", at + 1))
      ++runs;
    EXPECT_EQ(runs, 1u) << r;
  }
  EXPECT_NE(reports[2].find("not restarted (2 restarts in a row)"), std::string::npos)
      << reports[2];
}

}  // namespace

namespace {

// Every shipped scenario loads (executables found, files there, no cycle), and its tasks come
// before what waits for them.
TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"staircase", "table", "swing-door"}) {
    const auto s =
        sn::Scenario::load(std::string(AFFORD_SCENARIOS_DIR) + "/" + name + ".yaml", kBin);
    EXPECT_EQ(s.name, name);
    std::vector<std::string> started;
    for (const auto& c : s.components) {
      for (const auto& a : c.after)
        EXPECT_NE(std::find(started.begin(), started.end(), a), started.end())
            << name << ": " << c.name << " before " << a;
      started.push_back(c.name);
    }
    EXPECT_TRUE(
        std::any_of(s.components.begin(), s.components.end(), [](const auto& c) { return c.task; }))
        << name << " makes its maps";
  }
}

}  // namespace

namespace {

TEST(Scenario, OverridesForOneRunAreCheckedLikeTheFile) {
  auto s = sn::Scenario::load(
      file("scenario: o\ncomponents:\n  - {name: t, executable: afford-example-talker}\n"), kBin);
  s.apply_overrides({"t.rate_hz=5", "dds.transport=udp", "dds.domain=12"});
  EXPECT_EQ(s.components[0].params.at("rate_hz"), "5");
  EXPECT_EQ(s.dds.transport, "udp");
  EXPECT_EQ(*s.dds.domain, 12);
  expect_throw_with<sn::ScenarioError>([&] { s.apply_overrides({"x.rate_hz=5"}); },
                                       {"no component 'x'"});
  expect_throw_with<sn::ScenarioError>([&] { s.apply_overrides({"dds.transport=tcp"}); },
                                       {"dds.transport must be shm,udp, udp or shm"});
  expect_throw_with<sn::ScenarioError>([&] { s.apply_overrides({"dds.domain=300"}); }, {"0..232"});
  expect_throw_with<sn::ScenarioError>([&] { s.apply_overrides({"rate_hz=5"}); },
                                       {"give COMPONENT.KEY=VALUE"});
}

TEST(Systemd, UnitsRunTheHostsLauncherWithQuotedArguments) {
  EXPECT_EQ(sn::systemd_quote("/usr/bin/afford"), "/usr/bin/afford");
  EXPECT_EQ(sn::systemd_quote("/robot data/100% $HOME"), "\"/robot data/100%% $$HOME\"");
  EXPECT_EQ(sn::systemd_quote("a\"b"), "\"a\\\"b\"");
  const auto s = sn::Scenario::load(file(R"(scenario: lab
description: two PCs
hosts:
  pc1: {address: 10.20.0.1}
  pc2: {address: 10.20.0.2}
components:
  - {name: talker, executable: afford-example-talker, host: pc1}
)"),
                                    kBin);
  sn::UnitOptions o;
  o.afford_exe = "/opt/afford/bin/afford";
  o.scenario_file = "/etc/afford/my lab.yaml";
  o.host = "pc2";
  o.user = "robot";
  o.domain = 42;
  EXPECT_EQ(sn::unit_name(s, "pc2"), "afford-lab-pc2.service");
  const std::string unit = sn::systemd_unit(s, o);
  for (const std::string line :
       {"Description=afford scenario lab (host pc2): two PCs",
        "ExecStart=/opt/afford/bin/afford scenario start \"/etc/afford/my lab.yaml\" --host pc2 "
        "--run-dir %L/afford",
        "User=robot", "Environment=AFFORD_DOMAIN=42", "Restart=on-failure",
        "RestartPreventExitStatus=64 78", "WantedBy=multi-user.target"})
    EXPECT_NE(unit.find("\n" + line + "\n"), std::string::npos) << line << " in\n" << unit;
}

}  // namespace
