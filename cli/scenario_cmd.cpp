// afford scenario start FILE [--host NAME]: the launcher of one host (starts, supervises, stops);
// afford scenario stop FILE [--host NAME]: stops a scenario's launchers from any PC (over DDS);
// afford scenario status FILE: every component of every host, from the DDS heartbeats.
// (afford scenario install FILE: scenario_install.cpp.)
#include "scenario_cmd.hpp"
#include "validators.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include <fmt/format.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/heartbeat.hpp>
#include <afford/core/monitor.hpp>
#include <afford/core/node.hpp>
#include <afford/core/shm_cleanup.hpp>
#include <afford/msg/system_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/scenario/scenario.hpp>
#include <afford/scenario/supervisor.hpp>

extern char** environ;

namespace afford::cli {
namespace {

namespace fs = std::filesystem;
namespace sn = afford::scenario;
using Clock = std::chrono::steady_clock;

constexpr std::chrono::milliseconds kPollPeriod{50};
// The final clean-up: files last written this long ago (the segments of the participants that just
// ended were written until their end; a starting process maps its new files within microseconds).
constexpr std::chrono::milliseconds kFinalCleanMinAge{200};
constexpr std::chrono::milliseconds kFinalCleanDelay{250};
const char* kCommandTopic = "afford/system/scenario_command";

struct Options {
  std::string file, host, run_dir;
  std::vector<std::string> sets;  ///< COMPONENT.KEY=VALUE, dds.transport=..., dds.domain=...
  double wait_s = 3.0;
  bool detach = false;     ///< start: the launcher runs on in the background
  double up_wait_s = 300;  ///< start --detach: at most this long for the components to be up
};

// How long `stop` waits for this PC's launchers to exit once their components are gone.
constexpr std::chrono::seconds kLauncherExitWait{10};
// How long `start --detach` waits for the background launcher to say it supervises.
constexpr std::chrono::seconds kDetachWait{30};
// How often `start --detach` says what it still waits for.
constexpr std::chrono::seconds kUpProgressPeriod{5};

}  // namespace

std::string pick_host(const sn::Scenario& s, const std::string& given) {
  if (!given.empty()) {
    if (!s.host(given))
      throw sn::ScenarioError(fmt::format("{}: no host '{}' in the scenario", s.file, given));
    return given;
  }
  if (s.hosts.size() == 1) return s.hosts.front().name;
  if (s.host(host_name())) return host_name();
  throw sn::ScenarioError(fmt::format("{} names {} hosts: give --host (this machine is '{}')",
                                      s.file, s.hosts.size(), host_name()));
}

namespace {

// The host this PC is, for the tools (status, stop): the one whose address is on a local interface;
// else the one named like this machine; else the first.
std::string local_host(const sn::Scenario& s) {
  std::set<std::string> mine;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) == 0) {
    for (auto* a = list; a; a = a->ifa_next) {
      if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET) continue;
      char buf[INET_ADDRSTRLEN] = {};
      ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ifa_addr)->sin_addr, buf, sizeof buf);
      mine.insert(buf);
    }
    ::freeifaddrs(list);
  }
  for (const auto& h : s.hosts)
    if (!h.address.empty() && mine.count(h.address)) return h.name;
  if (s.host(host_name())) return host_name();
  return s.hosts.front().name;
}

// The launcher and the tools talk DDS like the scenario's components of that host.
Node::Options node_options(const sn::Scenario& s, const std::string& host,
                           const std::string& name) {
  sn::Component probe;
  probe.host = host;
  const auto scenario_env = s.environment(probe);
  const EnvLookup env = [&scenario_env](const char* k) -> const char* {
    const auto it = scenario_env.find(k);
    return it != scenario_env.end() ? it->second.c_str() : std::getenv(k);
  };
  Node::Options o;
  o.name = name;
  o.transport = TransportOptions::from_environment(env);
  o.domain_id = domain_id_from_environment(env);
  return o;
}

// The launcher's participant and heartbeat name: one launcher per scenario and host.
std::string launcher_name(const sn::Scenario& s, const std::string& host) {
  return "afford-scenario-" + s.name + "-" + host;
}

// A component is up once its heartbeat says it is active.
bool is_up(const std::vector<ComponentMonitor::Entry>& entries, const std::string& name) {
  for (const auto& e : entries)
    if (e.status.name() == name)
      return e.liveness == ComponentMonitor::Liveness::alive &&
             e.status.state() == msg::COMPONENT_ACTIVE;
  return false;
}

bool alive_and_active(const ComponentMonitor& mon, const std::string& name) {
  return is_up(mon.snapshot(), name);
}

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

// One launcher per scenario and host: a pid file that names a living launcher refuses a second.
bool claim_pid_file(const fs::path& pid_file, const sn::Scenario& s, const std::string& host) {
  if (std::ifstream in(pid_file); in) {
    pid_t other = 0;
    in >> other;
    if (other > 0 && ::kill(other, 0) == 0) {
      fmt::print(stderr, "scenario '{}' already runs on host '{}' (launcher pid {}, {})\n", s.name,
                 host, other, pid_file.string());
      return false;
    }
  }
  std::ofstream(pid_file) << ::getpid() << "\n";
  return true;
}

// Polls the supervisor until it is done, a component that ends the scenario has ended (its
// output, the scenario's result, is shown), a required component failed for good, or a stop comes.
void supervise(sn::Supervisor& sup, const std::vector<const sn::Component*>& mine,
               const std::atomic<bool>& stop, const std::atomic<bool>& commanded) {
  while (!stop && !commanded) {
    sup.poll(Clock::now());
    if (!sup.failure().empty()) {
      fmt::print(stderr, "--- the scenario stops: {}\n", sup.failure());
      return;
    }
    if (sup.done()) return;
    if (sup.scenario_over()) {
      for (const auto* c : mine) {
        if (!c->ends_scenario) continue;
        fmt::print("--- {} ({}):\n", c->name, sup.log_path(c->name));
        std::ifstream in(sup.log_path(c->name));
        for (std::string line; std::getline(in, line);) fmt::print("{}\n", line);
      }
      fmt::print("--- a component that ends the scenario has ended\n");
      return;
    }
    std::this_thread::sleep_for(kPollPeriod);
  }
}

// At most this long the launcher listens for components already on the domain (it ends once
// discovery has settled, about kCensusMinWait on a quiet domain).
constexpr std::chrono::milliseconds kStrayCensusWait{5000};

// Components of this host's part that already run outside the scenario (an `afford-perception &`
// left from an earlier shell): their samples would mix with the scenario's (the staircase's hold
// came out at 0.33 m instead of 1.08 m). Says which and returns true: the scenario is refused.
bool refuse_strays(const Node& node, const ComponentMonitor& monitor, const sn::Scenario& s,
                   const std::vector<const sn::Component*>& mine, const std::atomic<bool>& stop) {
  const auto census = take_census(node, monitor, kStrayCensusWait, [&] { return stop.load(); });
  bool any = false;
  for (const auto& e : census.entries) {
    const auto& st = e.status;
    const bool live = e.liveness == ComponentMonitor::Liveness::alive &&
                      st.state() != msg::COMPONENT_FINISHED && st.state() != msg::COMPONENT_FAILED;
    const bool ours = std::any_of(mine.begin(), mine.end(),
                                  [&](const sn::Component* c) { return c->name == st.name(); });
    if (!live || !ours) continue;
    fmt::print(stderr,
               "scenario '{}': a component named '{}' already runs on DDS domain {} outside this "
               "scenario ({}, pid {} on host '{}')\n",
               s.name, st.name(), node.domain_id(), st.kind(), st.pid(), st.host());
    any = true;
  }
  if (any)
    fmt::print(stderr,
               "its samples would mix with the scenario's: stop it first, or run the scenario on a "
               "domain of its own (--set dds.domain=N)\n");
  return any;
}

// The host's part of the scenario under a supervisor, with the launcher's heartbeat and its stop
// command; the exit code, and whether a component had to be killed.
int run_supervised(const sn::Scenario& s, const std::string& host,
                   const std::vector<const sn::Component*>& mine, const fs::path& logs,
                   const std::atomic<bool>& stop, bool& killed_any) {
  int rc = kExitOk;
  Node node(node_options(s, host, launcher_name(s, host)));
  // The launcher's own heartbeat: `afford scenario status` shows a dead launcher as dead.
  Heartbeat heartbeat(node, launcher_name(s, host), "afford-scenario");
  heartbeat.set_state(msg::COMPONENT_ACTIVE);
  heartbeat.start_thread();
  ComponentMonitor monitor(node);
  if (refuse_strays(node, monitor, s, mine, stop)) return kExitUnavailable;
  std::atomic<bool> commanded{false};
  auto commands = node.subscribe<msg::ScenarioCommand>(
      kCommandTopic,
      [&](const msg::ScenarioCommand& c) {
        if (c.scenario() == s.name && (c.host().empty() || c.host() == host) &&
            c.command() == "stop")
          commanded = true;
      },
      Qos::events());
  fmt::print("scenario '{}' on host '{}': {} components, logs in {}\n", s.name, host, mine.size(),
             logs.string());
  std::fflush(stdout);
  sn::Supervisor::Options so;
  so.host = host;
  so.log_dir = logs.string();
  so.up = [&](const std::string& name) { return alive_and_active(monitor, name); };
  so.report = [](const std::string& line) {
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  {
    sn::Supervisor sup(s, so);
    supervise(sup, mine, stop, commanded);
    if (stop || commanded)
      fmt::print("stopping scenario '{}' on host '{}'{}\n", s.name, host,
                 commanded ? " (asked over DDS)" : "");
    heartbeat.set_state(msg::COMPONENT_SHUTTING_DOWN);
    sup.stop();
    for (const auto& st : sup.status())
      if (st.state == sn::Supervisor::State::failed) rc = kExitFailure;
    killed_any = sup.killed_any();
  }
  heartbeat.finish(rc == kExitOk ? msg::COMPONENT_FINISHED : msg::COMPONENT_FAILED);
  return rc;
}

// The launcher's command line for the background (the same options, --detach left out).
std::vector<std::string> launcher_argv(const Options& o, const std::string& host) {
  std::error_code ec;
  std::vector<std::string> argv{fs::read_symlink("/proc/self/exe", ec).string(),
                                "scenario",
                                "start",
                                fs::absolute(o.file).string(),
                                "--host",
                                host};
  if (!o.run_dir.empty()) argv.insert(argv.end(), {"--run-dir", o.run_dir});
  for (const auto& x : o.sets) argv.insert(argv.end(), {"--set", x});
  return argv;
}

// A new session, its output to `log`, no terminal; the signal mask cleared (ours blocks SIGTERM
// for the signal thread). The launcher's pid, or -1 with errno's text in `error`.
pid_t spawn_detached(const std::vector<std::string>& argv, const fs::path& log,
                     std::string& error) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSID | POSIX_SPAWN_SETSIGMASK);
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, cargv[0], &fa, &attr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) error = std::strerror(rc);
  return rc == 0 ? pid : -1;
}

// The components of `host` that are not up (alive and active) yet; tasks are not waited for.
std::vector<std::string> not_up(const std::vector<ComponentMonitor::Entry>& entries,
                                const sn::Scenario& s, const std::string& host) {
  std::vector<std::string> out;
  for (const auto* c : s.on_host(host))
    if (!c->task && !is_up(entries, c->name)) out.push_back(c->name);
  return out;
}

// `start --detach`, after the launcher supervises: waits until every component of this host is up
// (its tasks, such as map generation, come first and may take minutes), saying what it waits for,
// so that `scenario status` then finds them; kExitOk, or why not (the launcher ended, too long).
int wait_until_up(const Options& o, const sn::Scenario& s, const std::string& host, pid_t pid,
                  const fs::path& log, const std::atomic<bool>& stop) {
  if (o.up_wait_s <= 0) return kExitOk;
  Node node(node_options(s, host, "afford-cli"));
  ComponentMonitor monitor(node);
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.up_wait_s);
  auto next_progress = Clock::now() + kUpProgressPeriod;
  for (;;) {
    monitor.wait_until([&](const auto& es) { return not_up(es, s, host).empty(); },
                       std::chrono::milliseconds(500));
    const auto waiting = not_up(monitor.snapshot(), s, host);
    if (waiting.empty()) return kExitOk;
    if (stop) {  // Ctrl-C ends the wait, not the scenario
      fmt::print(stderr,
                 "no longer waiting for {}; the scenario runs on (afford scenario stop {})\n",
                 fmt::join(waiting, ", "), o.file);
      return kExitFailure;
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      std::ifstream in(log);
      fmt::print(stderr, "the launcher ended before {} came up:\n{}", fmt::join(waiting, ", "),
                 std::string(std::istreambuf_iterator<char>(in), {}));
      return WIFEXITED(status) && WEXITSTATUS(status) != 0 ? WEXITSTATUS(status) : kExitFailure;
    }
    if (Clock::now() > deadline) {
      fmt::print(stderr,
                 "not up within {:g} s: {} (the launcher, pid {}, runs on: afford scenario status "
                 "{}; its log: {})\n",
                 o.up_wait_s, fmt::join(waiting, ", "), pid, o.file, log.string());
      return kExitFailure;
    }
    if (Clock::now() > next_progress) {
      fmt::print("waiting for {} to be up\n", fmt::join(waiting, ", "));
      std::fflush(stdout);
      next_progress += kUpProgressPeriod;
    }
  }
}

// `start --detach`: the launcher in the background; returns once it supervises and this host's
// components are up, or once it has ended (then with its exit code and its output).
int detach(const Options& o, const sn::Scenario& s, const std::string& host, const fs::path& base,
           const std::atomic<bool>& stop) {
  const fs::path log = base / (host + "-launcher.log");
  std::string error;
  const pid_t pid = spawn_detached(launcher_argv(o, host), log, error);
  if (pid < 0) {
    fmt::print(stderr, "cannot start the launcher: {}\n", error);
    return kExitFailure;
  }
  const std::string ready = fmt::format("scenario '{}' on host '{}':", s.name, host);
  const auto deadline = Clock::now() + kDetachWait;
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      std::ifstream in(log);
      fmt::print(stderr, "the launcher ended at once:\n{}",
                 std::string(std::istreambuf_iterator<char>(in), {}));
      return WIFEXITED(status) ? WEXITSTATUS(status) : kExitFailure;
    }
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    if (text.find(ready) != std::string::npos) break;
    if (Clock::now() > deadline) {
      fmt::print(stderr, "the launcher (pid {}) said nothing within {} s; its log: {}\n", pid,
                 kDetachWait.count(), log.string());
      return kExitFailure;
    }
    std::this_thread::sleep_for(kPollPeriod);  // a log line has no event to wait on
  }
  const int up = wait_until_up(o, s, host, pid, log, stop);
  if (up != kExitOk) return up;
  fmt::print(
      "scenario '{}' runs in the background on host '{}' (launcher pid {})\n"
      "  its output:  {}\n  status:      afford scenario status {}\n"
      "  stop:        afford scenario stop {}\n",
      s.name, host, pid, log.string(), o.file, o.file);
  return kExitOk;
}

int start(const Options& o, const std::atomic<bool>& stop, const std::string& bin_dir) {
  auto s = sn::Scenario::load(o.file, bin_dir);
  if (!o.run_dir.empty()) s.run_dir = o.run_dir;
  s.apply_overrides(o.sets);
  const auto host = pick_host(s, o.host);
  const auto mine = s.on_host(host);
  if (mine.empty()) {
    fmt::print(stderr, "{}: no component runs on host '{}'\n", o.file, host);
    return kExitConfig;
  }
  const fs::path base = fs::path(s.run_dir) / s.name;
  fs::create_directories(base);
  const fs::path pid_file = base / (host + ".pid");
  if (o.detach) return detach(o, s, host, base, stop);
  if (!claim_pid_file(pid_file, s, host)) return kExitFailure;
  const fs::path logs = base / (timestamp() + "-" + host);
  bool killed_any = false;
  const int rc = run_supervised(s, host, mine, logs, stop, killed_any);
  // A killed component leaves Fast DDS ports (and their semaphores) that the others keep mapped
  // while they run: once every participant of this host's scenario is gone, nothing maps them.
  if (killed_any) {
    std::this_thread::sleep_for(kFinalCleanDelay);
    const auto r = afford::shm::clean_stale("/dev/shm", kFinalCleanMinAge, /*own_maps=*/false);
    if (!r.removed.empty())
      fmt::print("removed {} shared-memory files left by killed components\n", r.removed.size());
  }
  fs::remove(pid_file);
  return rc;
}

// Asks the launchers over DDS and this PC's by its pid file (their pids in `local`); true once
// nothing of the scenario (of `host`, "" for all) is alive.
bool stop_launchers(const Options& o, const sn::Scenario& s, const std::string& host,
                    std::vector<pid_t>& local) {
  Node node(node_options(s, local_host(s), "afford-cli"));
  ComponentMonitor monitor(node);
  auto pub = node.publish<msg::ScenarioCommand>(kCommandTopic, Qos::events());
  msg::ScenarioCommand c;
  msg::stamp(c.header(), 1);
  c.scenario(s.name);
  c.host(host);
  c.command("stop");
  const bool reached =
      pub.wait_for_subscriptions(1, std::chrono::milliseconds(static_cast<int>(o.wait_s * 1000)));
  if (reached) {
    // Give every launcher (one per host) its discovery time too, then tell them all.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    pub.publish(c);
    pub.flush(std::chrono::milliseconds(2000));
  }
  // This PC's launcher also by its pid file (no DDS needed).
  for (const auto& h : s.hosts) {
    if (!host.empty() && h.name != host) continue;
    std::ifstream in(fs::path(s.run_dir) / s.name / (h.name + ".pid"));
    pid_t pid = 0;
    if (in >> pid && pid > 0 && ::kill(pid, SIGTERM) == 0) {
      fmt::print("sent SIGTERM to the launcher of '{}' (pid {})\n", h.name, pid);
      local.push_back(pid);
    }
  }
  if (!reached)
    fmt::print("no launcher of '{}' answered over DDS within {:.0f} s\n", s.name, o.wait_s);
  // Done when no component of the scenario (of that host) and no launcher is alive any more.
  const auto names = [&] {
    std::vector<std::string> n;
    for (const auto& x : s.components)
      if (!x.task && (host.empty() || x.host == host)) n.push_back(x.name);
    for (const auto& h : s.hosts)
      if (host.empty() || h.name == host) n.push_back(launcher_name(s, h.name));
    return n;
  }();
  const bool ended = monitor.wait_until(
      [&](const std::vector<ComponentMonitor::Entry>& es) {
        for (const auto& e : es)
          if (e.liveness == ComponentMonitor::Liveness::alive &&
              std::find(names.begin(), names.end(), e.status.name()) != names.end())
            return false;
        return true;
      },
      std::chrono::milliseconds(15000));
  fmt::print("{}\n", ended ? "stopped" : "some components still run after 15 s");
  return ended;
}

int stop_cmd(const Options& o, const std::string& bin_dir) {
  auto s = sn::Scenario::load(o.file, bin_dir);
  if (!o.run_dir.empty()) s.run_dir = o.run_dir;
  const std::string host = o.host.empty() ? "" : pick_host(s, o.host);
  std::vector<pid_t> local;
  const bool ended = stop_launchers(o, s, host, local);
  // A launcher cleans what killed components left once its participants are gone, but this tool
  // maps the files of those it talked to until its participant is gone, and each saw the other
  // alive: the last one out (this one, once this PC's launchers have exited) cleans.
  const auto deadline = Clock::now() + kLauncherExitWait;
  for (const pid_t pid : local)
    while (::kill(pid, 0) == 0 && Clock::now() < deadline)
      std::this_thread::sleep_for(kPollPeriod);  // not our child: no wait for its exit
  if (ended) {
    const auto r = afford::shm::clean_stale("/dev/shm", kFinalCleanMinAge, /*own_maps=*/false);
    if (!r.removed.empty())
      fmt::print("removed {} shared-memory files of ended processes\n", r.removed.size());
  }
  return ended ? kExitOk : kExitFailure;
}

// One row of `scenario status`: host is the scenario's, machine the heartbeat's host name.
void status_row(const std::string& name, const std::string& host, const std::string& liveness,
                const std::string& state, const std::string& pid, const std::string& uptime,
                const std::string& machine, const std::string& note) {
  fmt::print("{:<20} {:<12} {:<10} {:<14} {:>8} {:>10}  {:<14} {}\n", name, host, liveness, state,
             pid, uptime, machine, note);
}

int status_cmd(const Options& o, const std::string& bin_dir) {
  const auto s = sn::Scenario::load(o.file, bin_dir);
  Node node(node_options(s, local_host(s), "afford-cli"));
  ComponentMonitor monitor(node);
  // Discovery has no end marker: listen until every component of the file has been heard of, or
  // for the whole wait (a discovery round is ~10 ms, an unlucky one ~2.6 s).
  std::vector<std::string> expected_names;
  for (const auto& c : s.components)
    if (!c.task) expected_names.push_back(c.name);
  for (const auto& h : s.hosts) expected_names.push_back(launcher_name(s, h.name));
  monitor.wait_until(
      [&](const std::vector<ComponentMonitor::Entry>& es) {
        for (const auto& n : expected_names)
          if (std::none_of(es.begin(), es.end(),
                           [&](const auto& e) { return e.status.name() == n; }))
            return false;
        return true;
      },
      std::chrono::milliseconds(static_cast<int>(o.wait_s * 1000)));
  const auto entries = monitor.snapshot();
  fmt::print("scenario '{}' ({} hosts)\n", s.name, s.hosts.size());
  status_row("component", "host", "liveness", "state", "pid", "uptime_s", "machine", "last error");
  int up = 0, expected = 0, launchers_up = 0;
  const auto find = [&](const std::string& name) {
    return std::find_if(entries.begin(), entries.end(),
                        [&](const auto& e) { return e.status.name() == name; });
  };
  // One row per host for its launcher (the supervisor of that host's components).
  for (const auto& h : s.hosts) {
    const auto it = find(launcher_name(s, h.name));
    const bool alive = it != entries.end() && it->liveness == ComponentMonitor::Liveness::alive;
    launchers_up += alive;
    if (it == entries.end())
      status_row("(launcher)", h.name, "absent", "-", "-", "-", "-",
                 "no supervision: `afford scenario start` on that host");
    else
      status_row("(launcher)", h.name, to_string(it->liveness), to_string(it->status.state()),
                 std::to_string(it->status.pid()), fmt::format("{:.1f}", it->status.uptime_s()),
                 it->status.host(),
                 alive ? "" : "no supervision: `afford scenario start` on that host");
  }
  for (const auto& c : s.components) {
    if (c.task) {
      status_row(c.name, c.host, "-", "(task)", "-", "-", "-", "");
      continue;
    }
    ++expected;
    const auto it = find(c.name);
    if (it == entries.end()) {
      status_row(c.name, c.host, "absent", "-", "-", "-", "-", "");
      continue;
    }
    up += it->liveness == ComponentMonitor::Liveness::alive;
    status_row(c.name, c.host, to_string(it->liveness), to_string(it->status.state()),
               std::to_string(it->status.pid()), fmt::format("{:.1f}", it->status.uptime_s()),
               it->status.host(), it->status.last_error());
  }
  const int launchers = static_cast<int>(s.hosts.size());
  fmt::print("{} of {} components alive, {} of {} launchers\n", up, expected, launchers_up,
             launchers);
  return up == expected && launchers_up == launchers ? kExitOk : kExitFailure;
}

template <class F>
int guarded(F f) {
  try {
    return f();
  } catch (const sn::ScenarioError& e) {
    fmt::print(stderr, "afford scenario: {}\n", e.what());
    return kExitConfig;
  }
}

}  // namespace

std::string own_bin_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

void add_scenario_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop,
                           const std::string& bin_dir) {
  auto* sc =
      app.add_subcommand("scenario", "deploy scenarios: components over one or several robot PCs");
  sc->require_subcommand(1);
  auto o = std::make_shared<Options>();
  const auto common = [&](CLI::App* c, const char* host_help) {
    c->add_option("file", o->file, "scenario file (YAML)")->required()->check(CLI::ExistingFile);
    c->add_option("--host", o->host, host_help);
  };
  auto* start_c = sc->add_subcommand(
      "start", "start this host's components in order and supervise them (Ctrl-C stops)");
  common(start_c,
         "which host of the scenario this PC is (default: the only one, or this machine's name)");
  start_c->add_option("--run-dir", o->run_dir,
                      "where the logs go (default: the file's run_dir, else /tmp/afford-runs)");
  start_c->add_option(
      "--set", o->sets,
      "override for this run: COMPONENT.KEY=VALUE (a parameter), dds.transport=udp, dds.domain=N");
  start_c->add_flag("-d,--detach", o->detach,
                    "run the launcher in the background (its output to a log); return once this "
                    "host's components are up");
  start_c
      ->add_option("--up-wait", o->up_wait_s,
                   "with --detach: at most this many seconds for the components to be up (0: "
                   "return once the launcher supervises)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  start_c->callback(
      [o, &rc, &stop, bin_dir] { rc = guarded([&] { return start(*o, stop, bin_dir); }); });
  auto* stop_c = sc->add_subcommand(
      "stop", "stop a scenario's components (SIGTERM, then SIGKILL) from any PC");
  common(stop_c, "stop only this host (default: every host)");
  stop_c->add_option("--wait", o->wait_s, "seconds to wait for the launchers")
      ->check(kSeconds)
      ->capture_default_str();
  stop_c->add_option("--run-dir", o->run_dir,
                     "the launchers' --run-dir (their pid files on this PC)");
  stop_c->callback([o, &rc, bin_dir] { rc = guarded([&] { return stop_cmd(*o, bin_dir); }); });
  auto* status_c =
      sc->add_subcommand("status", "every component of every host, from its DDS heartbeat");
  common(status_c, "unused (the host of this PC is found from its addresses)");
  status_c->add_option("--wait", o->wait_s, "at most this long to listen for heartbeats (s)")
      ->check(kSeconds)
      ->capture_default_str();
  status_c->callback([o, &rc, bin_dir] { rc = guarded([&] { return status_cmd(*o, bin_dir); }); });
  add_scenario_install_command(*sc, rc, bin_dir);
}

}  // namespace afford::cli
