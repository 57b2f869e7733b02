#include <afford/scenario/supervisor.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/shm_cleanup.hpp>

extern char** environ;

namespace afford::scenario {
namespace {

namespace fs = std::filesystem;

// A component that ran this long without failing has its restart count (and back-off) reset.
constexpr std::chrono::seconds kHealthyRun{30};

// Exit codes (sysexits.h, core/exit_codes.hpp) that no restart can fix: a wrong command line, a
// service or device this host lacks (no SocketCAN), a bad parameter or file. Empty for the others.
std::string hopeless(int status) {
  if (!WIFEXITED(status)) return "";
  switch (WEXITSTATUS(status)) {
    case kExitUsage:
      return "a usage error";
    case kExitUnavailable:
      return "something it needs is unavailable on this host";
    case kExitConfig:
      return "a configuration error";
    default:
      return "";
  }
}

std::string describe(int status) {
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return "ended";
}

}  // namespace

const char* to_string(Supervisor::State s) {
  switch (s) {
    case Supervisor::State::waiting:
      return "waiting";
    case Supervisor::State::running:
      return "running";
    case Supervisor::State::backing_off:
      return "restarting";
    case Supervisor::State::finished:
      return "finished";
    case Supervisor::State::failed:
      return "failed";
    case Supervisor::State::stopped:
      return "stopped";
  }
  return "?";
}

Supervisor::Supervisor(const Scenario& scenario, Options options)
    : scenario_(scenario),
      options_(std::move(options)),
      components_(scenario.on_host(options_.host)) {
  fs::create_directories(options_.log_dir);
  for (const auto* c : components_) {
    Status st;
    st.name = c->name;
    status_.push_back(st);
  }
  restart_at_.resize(components_.size());
  started_at_.resize(components_.size());
}

Supervisor::~Supervisor() {
  stop();
}

void Supervisor::say(const std::string& line) const {
  if (options_.report) options_.report(line);
}

std::string Supervisor::log_path(const std::string& component) const {
  return (fs::path(options_.log_dir) / (component + ".log")).string();
}

std::string Supervisor::log_tail(const std::string& component) const {
  std::ifstream in(log_path(component));
  std::deque<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("=== start ", 0) == 0) lines.clear();  // the last run's lines only
    lines.push_back(l);
    if (lines.size() > options_.log_tail_lines) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += "    | " + l + "\n";
  return out;
}

std::vector<std::string> Supervisor::unmet(const Component& c) const {
  std::vector<std::string> out;
  for (const auto& a : c.after) {
    const auto* dep = scenario_.find(a);
    if (dep->task) {  // on this host (the scenario checks it): its exit 0
      const auto it = std::find_if(status_.begin(), status_.end(),
                                   [&](const Status& s) { return s.name == a; });
      if (it == status_.end() || it->state != State::finished) out.push_back(a + " (to finish)");
    } else if (!options_.up || !options_.up(a)) {
      out.push_back(a + " (no heartbeat yet)");
    }
  }
  return out;
}

void Supervisor::note_waits(Clock::time_point now) {
  if (!first_poll_) first_poll_ = now;
  const auto since = last_wait_note_.value_or(*first_poll_);
  if (now - since < kWaitNotePeriod) return;
  last_wait_note_ = now;
  for (size_t i = 0; i < components_.size(); ++i) {
    if (status_[i].state != State::waiting) continue;
    const auto waits = unmet(*components_[i]);
    if (!waits.empty())
      say(fmt::format("{}: waits for {}", components_[i]->name, fmt::join(waits, ", ")));
  }
}

void Supervisor::start(size_t i, Clock::time_point now) {
  const auto& c = *components_[i];
  auto& st = status_[i];
  // Log: appended across restarts, each start marked.
  const auto log = log_path(c.name);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    st.last_exit = fmt::format("cannot open its log {}: {}", log, std::strerror(errno));
    give_up(i, st.last_exit);
    return;
  }
  const auto argv = c.argv();
  {
    const auto line =
        fmt::format("=== start {} of {}: {}\n", st.starts + 1, c.name, fmt::join(argv, " "));
    [[maybe_unused]] const auto n = ::write(fd, line.data(), line.size());
  }
  // Environment: ours, then the scenario's for this component.
  std::map<std::string, std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : scenario_.environment(c)) env[k] = v;
  env["AFFORD_RUN_DIR"] = options_.log_dir;  // where a component may write its results
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> cargv, cenv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  for (const auto& e : env_strings) cenv.push_back(const_cast<char*>(e.c_str()));
  cenv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own process group: a Ctrl-C at the launcher's terminal reaches the launcher only, which
  // stops the components in order.
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigset_t dfl;
  sigemptyset(&dfl);
  sigaddset(&dfl, SIGINT);
  sigaddset(&dfl, SIGTERM);
  sigaddset(&dfl, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &dfl);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, c.path.c_str(), &fa, &attr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  ::close(fd);
  ++st.starts;
  if (rc != 0) {
    st.last_exit = fmt::format("cannot start {}: {}", c.path, std::strerror(rc));
    give_up(i, st.last_exit);
    return;
  }
  st.pid = pid;
  st.state = State::running;
  started_at_[i] = now;
  say(fmt::format("{}: started (pid {}{}), log {}", c.name, pid,
                  st.starts > 1 ? fmt::format(", start {}", st.starts) : std::string(), log));
}

void Supervisor::poll(Clock::time_point now) {
  for (size_t i = 0; i < components_.size(); ++i) {
    auto& st = status_[i];
    if (st.state != State::running) continue;
    int status = 0;
    if (::waitpid(st.pid, &status, WNOHANG) == st.pid) reap(i, status, now);
  }
  note_waits(now);
  // Start what waits and is ready.
  for (size_t i = 0; i < components_.size(); ++i) {
    auto& st = status_[i];
    if ((st.state == State::waiting && ready(*components_[i])) ||
        (st.state == State::backing_off && now >= restart_at_[i])) {
      start(i, now);
    }
  }
}

void Supervisor::reap(size_t i, int status, Clock::time_point now) {
  const auto& c = *components_[i];
  auto& st = status_[i];
  st.pid = -1;
  st.last_exit = describe(status);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (WIFSIGNALED(status)) {
    killed_any_ = true;
    afford::shm::clean_stale();  // what a killed process left in /dev/shm (its segment)
  }
  if (now - started_at_[i] >= kHealthyRun) st.restarts = 0;
  const std::string why_not = hopeless(status);
  const bool again = why_not.empty() &&
                     (c.restart == Restart::always || (c.restart == Restart::on_failure && !ok));
  if (ok && !again) {
    st.state = State::finished;
    scenario_over_ |= c.ends_scenario;
    say(fmt::format("{}: finished ({})", c.name, st.last_exit));
    return;
  }
  const std::string what = (ok ? "ended: " : "crashed: ") + st.last_exit;
  const std::string tail = ok ? std::string() : "\n" + log_tail(c.name);
  if (!why_not.empty()) {
    give_up(
        i, fmt::format("{}; not restarted: {}, which a restart cannot fix{}", what, why_not, tail));
  } else if (!again || st.restarts >= c.max_restarts) {
    give_up(i, fmt::format("{}; not restarted ({}){}", what,
                           again ? fmt::format("{} restarts in a row", st.restarts)
                                 : "restart: " + std::string(to_string(c.restart)),
                           tail));
  } else {
    // Back-off: initial, doubled per restart in a row, at most max.
    auto delay = c.backoff_initial;
    for (int k = 0; k < st.restarts && delay < c.backoff_max; ++k) delay *= 2;
    delay = std::min(delay, c.backoff_max);
    ++st.restarts;
    st.state = State::backing_off;
    restart_at_[i] = now + delay;
    say(fmt::format("{}: {}; restart {} of {} in {:.1f} s{}", c.name, what, st.restarts,
                    c.max_restarts, std::chrono::duration<double>(delay).count(), tail));
  }
}

void Supervisor::give_up(size_t i, const std::string& why) {
  const auto& c = *components_[i];
  status_[i].state = State::failed;
  say(fmt::format("{}: {}", c.name, why));
  scenario_over_ |= c.ends_scenario;
  if (c.required && failure_.empty()) {
    scenario_over_ = true;
    failure_ = fmt::format("'{}' failed for good ({}), and the scenario needs it (required: true)",
                           c.name, status_[i].last_exit);
  }
  // What waits for it here can never start.
  for (size_t j = 0; j < components_.size(); ++j) {
    const auto& after = components_[j]->after;
    if (status_[j].state == State::waiting &&
        std::find(after.begin(), after.end(), c.name) != after.end()) {
      status_[j].last_exit = "never started";
      give_up(j, fmt::format("can never start: {} failed", c.name));
    }
  }
}

void Supervisor::stop() {
  std::vector<size_t> running;
  for (size_t i = components_.size(); i-- > 0;) {
    auto& st = status_[i];
    if (st.state == State::waiting || st.state == State::backing_off) st.state = State::stopped;
    if (st.state == State::running) running.push_back(i);
  }
  if (running.empty()) return;
  for (size_t i : running) ::kill(status_[i].pid, SIGTERM);  // reverse start order
  const auto deadline = Clock::now() + options_.stop_grace;
  bool killed = false, sent_kill = false;
  for (;;) {
    bool left = false;
    for (size_t i : running) {
      auto& st = status_[i];
      if (st.pid < 0) continue;
      int status = 0;
      if (::waitpid(st.pid, &status, WNOHANG) == st.pid) {
        st.pid = -1;
        st.last_exit = describe(status);
        st.state = State::stopped;
        killed |= WIFSIGNALED(status);
        killed_any_ |= WIFSIGNALED(status);
        say(fmt::format("{}: stopped ({})", components_[i]->name, st.last_exit));
      } else {
        left = true;
      }
    }
    if (!left) break;
    if (!sent_kill && Clock::now() >= deadline) {
      for (size_t i : running)
        if (status_[i].pid > 0) {
          say(fmt::format("{}: no exit {:.0f} s after SIGTERM: SIGKILL", components_[i]->name,
                          std::chrono::duration<double>(options_.stop_grace).count()));
          ::kill(status_[i].pid, SIGKILL);
        }
      sent_kill = killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (killed) {
    const auto r = afford::shm::clean_stale();
    if (!r.removed.empty())
      say(fmt::format("removed {} shared-memory files of killed processes", r.removed.size()));
  }
}

bool Supervisor::done() const {
  return std::all_of(status_.begin(), status_.end(), [](const Status& s) {
    return s.state == State::finished || s.state == State::failed || s.state == State::stopped;
  });
}

}  // namespace afford::scenario
