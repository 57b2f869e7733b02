#pragma once
// A scenario: components composed into a deployment over one or several robot PCs (as ArmarX's
// scenarios). A YAML file names each component's executable, parameters, host, restart policy,
// what it waits for and its environment, and the DDS settings of the whole. load() refuses a
// malformed file before anything starts, naming the line at fault. docs/scenarios.md describes
// the format.
#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace afford::scenario {

/// Where the logs of a scenario go that names no run_dir (and is started without --run-dir).
inline constexpr const char* kDefaultRunDir = "/tmp/afford-runs";

/// A malformed scenario; the message names file and line.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The values of dds.transport (AFFORD_TRANSPORT): shm,udp, udp or shm.
bool valid_transport(const std::string& transport);

enum class Restart { never, on_failure, always };
const char* to_string(Restart r);

struct Host {
  std::string name;
  std::string address;  ///< IPv4 address of its DDS interface ("" on a single-host scenario)
  int line = 0;
};

struct Component {
  std::string name;        ///< unique; the instance name (--name) and the heartbeat's key
  std::string executable;  ///< as written
  std::string path;  ///< resolved: next to the `afford` tool, on PATH, or relative to the file
  std::string host;
  std::map<std::string, std::string> params;  ///< inline: --set key=value (value as YAML text)
  std::string params_file;        ///< --params FILE (resolved against the file's folder)
  std::vector<std::string> args;  ///< extra arguments, after the parameters
  std::map<std::string, std::string> env;
  std::vector<std::string>
      after;          ///< started once these are up (their heartbeat, or a task's exit 0)
  bool task = false;  ///< runs to completion (exit 0) instead of serving; no heartbeat
  bool ends_scenario =
      false;  ///< when it ends for good (finished or failed), its host's scenario stops
  /// When it fails for good (not restarted any more), its host's scenario stops, non-zero: what
  /// needs it would wait for ever. false: the rest goes on without it (and what waits for it
  /// fails too).
  bool required = true;
  Restart restart = Restart::on_failure;
  int max_restarts = 5;  ///< in a row; then it is left failed
  std::chrono::milliseconds backoff_initial{500}, backoff_max{8000};  ///< doubled per restart
  int line = 0;
  /// The command line the launcher runs.
  std::vector<std::string> argv() const;
};

struct DdsSettings {
  std::optional<int> domain;          ///< default: AFFORD_DOMAIN, else 0
  std::string transport = "shm,udp";  ///< AFFORD_TRANSPORT for every component
  /// Multi-host: UDP on each host's address and unicast discovery to every host (set when the
  /// scenario names hosts with addresses); single host: loopback only (the framework's default).
  bool multi_host = false;
};

struct Scenario {
  std::string file, dir, name, description;
  DdsSettings dds;
  std::vector<Host> hosts;            ///< at least one ("localhost" when the file names none)
  std::vector<Component> components;  ///< in a start order: every component after what it waits for
  std::string run_dir;                ///< logs: <run_dir>/<name>/<timestamp>-<host>/<component>.log

  /// Reads and checks a scenario: unknown keys, missing or non-executable executables, duplicate
  /// names, unknown hosts or dependencies, dependency cycles and bad values are ScenarioErrors
  /// naming the line. bin_dir: where afford's executables are (the `afford` tool's folder).
  static Scenario load(const std::string& file, const std::string& bin_dir);

  /// Overrides for one run, checked like the file (`afford scenario start --set`):
  /// COMPONENT.KEY=VALUE sets a parameter, dds.transport=... and dds.domain=N the DDS settings.
  void apply_overrides(const std::vector<std::string>& sets);

  const Component* find(const std::string& name) const;
  const Host* host(const std::string& name) const;
  /// The components of one host, in start order.
  std::vector<const Component*> on_host(const std::string& host) const;
  /// The environment a component runs with: its own, plus the scenario's DDS settings for its host.
  std::map<std::string, std::string> environment(const Component& c) const;
};

}  // namespace afford::scenario
