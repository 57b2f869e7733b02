#pragma once
// Starts the components of one host of a scenario in dependency order and supervises them:
// a component waits until what it is `after` is up (another component's heartbeat, or a task's
// exit 0), a crash is reported with its exit status and the tail of its log and restarted with
// back-off per its policy (not after exit 64/69/78), a required component that fails for good ends
// the scenario, stop() ends everything cleanly (SIGTERM, SIGKILL after a grace) and
// removes what killed processes left in /dev/shm. No DDS here: `up` says whether a component's
// heartbeat is alive (the launcher asks a ComponentMonitor), so tests can drive it.
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <afford/scenario/scenario.hpp>

namespace afford::scenario {

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;
  /// How often a component that waits says for what (a peer on another PC may take a while).
  static constexpr std::chrono::seconds kWaitNotePeriod{10};
  struct Options {
    std::string host;  ///< which host's components
    std::string
        log_dir;  ///< one <component>.log each (created); components get it as AFFORD_RUN_DIR
    std::chrono::milliseconds stop_grace{5000};
    /// Whether a component's heartbeat is alive (any host); components waited for are "up" then.
    std::function<bool(const std::string& component)> up;
    /// Progress and crash reports, one line each.
    std::function<void(const std::string& line)> report;
    size_t log_tail_lines = 20;
  };
  enum class State { waiting, running, backing_off, finished, failed, stopped };
  struct Status {
    std::string name;
    State state = State::waiting;
    pid_t pid = -1;
    int restarts = 0;  ///< in a row (reset after a component ran 30 s)
    int starts = 0;
    std::string last_exit;  ///< "exit status 1", "killed by signal 9"
  };

  Supervisor(const Scenario& scenario, Options options);
  ~Supervisor();  ///< stops whatever still runs
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Reaps exited children, reports and restarts them, starts the ones whose dependencies are up.
  /// Call every few tens of milliseconds.
  void poll(Clock::time_point now);
  /// SIGTERM to every running component (the reverse of the start order), SIGKILL after the grace;
  /// then removes the shared-memory files of dead processes. Returns once all have ended.
  void stop();
  const std::vector<Status>& status() const { return status_; }
  /// True when nothing of this host runs or waits any more (all finished, failed or stopped).
  bool done() const;
  /// Whether a component ended by a signal this run (it may have left files in /dev/shm that only
  /// a clean-up after every participant of the host has gone can take: see the launcher).
  bool killed_any() const { return killed_any_; }
  /// A component marked ends_scenario has ended for good, or a required one failed for good: the
  /// launcher stops the rest.
  bool scenario_over() const { return scenario_over_; }
  /// Why the scenario cannot go on: the first required component that failed for good ("" if
  /// none did).
  const std::string& failure() const { return failure_; }
  /// The last lines of a component's log (of its last start).
  std::string log_tail(const std::string& component) const;
  std::string log_path(const std::string& component) const;

 private:
  struct Proc;
  void start(size_t i, Clock::time_point now);
  /// A child ended with `status` (waitpid's): finished, restarted with back-off, or given up. Exit
  /// 64, 69 and 78 are never restarted (usage, unavailable, configuration: a restart cannot fix
  /// them), and each crash shows the log of that run only.
  void reap(size_t i, int status, Clock::time_point now);
  /// Leaves component i failed, says why; a required one ends the scenario, and what waits for it
  /// on this host fails too (it can never start).
  void give_up(size_t i, const std::string& why);
  bool ready(const Component& c) const { return unmet(c).empty(); }
  /// What c still waits for: the peers without a heartbeat, the tasks not finished.
  std::vector<std::string> unmet(const Component& c) const;
  /// Says, every kWaitNotePeriod, what each waiting component waits for (a peer that never sends a
  /// heartbeat was waited for silently, for ever).
  void note_waits(Clock::time_point now);
  void say(const std::string& line) const;

  const Scenario& scenario_;
  Options options_;
  std::vector<const Component*> components_;
  std::vector<Status> status_;
  std::vector<Clock::time_point> restart_at_, started_at_;
  std::optional<Clock::time_point> first_poll_, last_wait_note_;
  bool killed_any_ = false, scenario_over_ = false;
  std::string failure_;
};

const char* to_string(Supervisor::State s);

}  // namespace afford::scenario
