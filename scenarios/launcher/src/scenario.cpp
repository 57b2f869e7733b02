#include <afford/scenario/scenario.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>

#include <afford/core/yaml_checks.hpp>

namespace afford::scenario {
namespace {

namespace fs = std::filesystem;
namespace y = afford::yaml;

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& what) {
  y::fail<ScenarioError>(file, n, what);
}

std::string text(const std::string& file, const YAML::Node& n, const std::string& what) {
  if (!n || !n.IsScalar()) fail(file, n, what + " must be a text");
  return n.as<std::string>();
}

std::vector<std::string> texts(const std::string& file, const YAML::Node& n,
                               const std::string& what) {
  if (!n.IsSequence()) fail(file, n, what + " must be a list");
  std::vector<std::string> out;
  for (const auto& x : n) out.push_back(text(file, x, what + " item"));
  return out;
}

std::map<std::string, std::string> scalar_map(const std::string& file, const YAML::Node& n,
                                              const std::string& what) {
  if (!n.IsMap()) fail(file, n, what + " must be a map");
  std::map<std::string, std::string> out;
  for (const auto& kv : n) {
    // A value goes to --set key=value as YAML text: lists and maps keep their YAML form.
    YAML::Emitter e;
    e << YAML::Flow << kv.second;
    out[kv.first.as<std::string>()] =
        kv.second.IsScalar() ? kv.second.as<std::string>() : std::string(e.c_str());
  }
  return out;
}

// ${scenario_dir} (the file's folder) and ${bin_dir} in texts, so that files name their data
// relative to themselves.
// ${cache_dir}: $XDG_CACHE_HOME/afford (else ~/.cache/afford, else /tmp/afford-cache), made on
// first use: what a scenario makes once and keeps (reachability maps).
std::string cache_dir() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const fs::path d = xdg && *xdg     ? fs::path(xdg) / "afford"
                     : home && *home ? fs::path(home) / ".cache" / "afford"
                                     : fs::path("/tmp/afford-cache");
  std::error_code ec;
  fs::create_directories(d, ec);
  return d.string();
}

std::string expand(std::string s, const std::string& dir, const std::string& bin_dir) {
  if (s.find("${cache_dir}") != std::string::npos) {
    const auto c = cache_dir();
    for (size_t at = s.find("${cache_dir}"); at != std::string::npos;
         at = s.find("${cache_dir}", at + c.size()))
      s.replace(at, 12, c);
  }
  for (const auto& [k, v] :
       {std::pair<std::string, std::string>{"${scenario_dir}", dir}, {"${bin_dir}", bin_dir}}) {
    for (size_t at = s.find(k); at != std::string::npos; at = s.find(k, at + v.size()))
      s.replace(at, k.size(), v);
  }
  return s;
}

bool executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

std::string resolve_executable(const std::string& exe, const std::string& dir,
                               const std::string& bin_dir) {
  if (exe.find('/') != std::string::npos) {
    const fs::path p = fs::path(exe).is_absolute() ? fs::path(exe) : fs::path(dir) / exe;
    return executable(p) ? p.lexically_normal().string() : std::string();
  }
  if (!bin_dir.empty() && executable(fs::path(bin_dir) / exe))
    return (fs::path(bin_dir) / exe).string();
  if (const char* path = std::getenv("PATH")) {
    std::string all(path);
    for (size_t a = 0; a <= all.size();) {
      const size_t b = std::min(all.find(':', a), all.size());
      const fs::path p = fs::path(all.substr(a, b - a)) / exe;
      if (b > a && executable(p)) return p.string();
      a = b + 1;
    }
  }
  return {};
}

Restart parse_restart(const std::string& file, const YAML::Node& n) {
  const auto s = text(file, n, "restart");
  if (s == "never") return Restart::never;
  if (s == "on-failure") return Restart::on_failure;
  if (s == "always") return Restart::always;
  fail(file, n, "restart must be never, on-failure or always, not '" + s + "'");
}

constexpr int kMaxDomain = 232;  // DDS domain ids Fast DDS accepts with its default port mapping
constexpr const char* kTransportsHelp = "dds.transport must be shm,udp, udp or shm";

}  // namespace

bool valid_transport(const std::string& t) {
  return t == "shm,udp" || t == "udp,shm" || t == "udp" || t == "shm";
}

void Scenario::apply_overrides(const std::vector<std::string>& sets) {
  for (const auto& x : sets) {
    const auto dot = x.find('.'), eq = x.find('=');
    if (dot == std::string::npos || eq == std::string::npos || dot > eq || dot == 0 ||
        eq == dot + 1)
      throw ScenarioError(fmt::format("--set '{}': give COMPONENT.KEY=VALUE", x));
    const auto who = x.substr(0, dot), key = x.substr(dot + 1, eq - dot - 1),
               value = x.substr(eq + 1);
    if (who == "dds" && key == "transport") {
      if (!valid_transport(value))
        throw ScenarioError(fmt::format("--set '{}': {}", x, kTransportsHelp));
      dds.transport = value;
    } else if (who == "dds" && key == "domain") {
      char* end = nullptr;
      const long d = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || d < 0 || d > kMaxDomain)
        throw ScenarioError(fmt::format("--set '{}': dds.domain must be 0..{}", x, kMaxDomain));
      dds.domain = static_cast<int>(d);
    } else {
      const auto it = std::find_if(components.begin(), components.end(),
                                   [&](const auto& c) { return c.name == who; });
      if (it == components.end())
        throw ScenarioError(fmt::format("--set '{}': {} has no component '{}'", x, file, who));
      it->params[key] = value;
    }
  }
}

const char* to_string(Restart r) {
  switch (r) {
    case Restart::never:
      return "never";
    case Restart::on_failure:
      return "on-failure";
    case Restart::always:
      return "always";
  }
  return "?";
}

std::vector<std::string> Component::argv() const {
  std::vector<std::string> a{path};
  // An afford component takes its instance name and parameters; so does a task that has any (an
  // afford component run to completion: afford-verify with exit_when_done), not a tool's command
  // line (afford reachability generate: its args only).
  if (!task || !params.empty() || !params_file.empty()) {
    a.insert(a.end(), {"--name", name});
    if (!params_file.empty()) a.insert(a.end(), {"--params", params_file});
    for (const auto& [k, v] : params) a.insert(a.end(), {"--set", k + "=" + v});
  }
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

namespace {

using NodesByName = std::map<std::string, const YAML::Node>;

// The scenario's name, description and run folder.
void parse_header(const std::string& file, const YAML::Node& root, const std::string& bin_dir,
                  Scenario& s) {
  if (!root["scenario"])
    throw ScenarioError(file + ":1: the scenario needs a name (scenario: NAME)");
  s.name = text(file, root["scenario"], "scenario");
  if (s.name.empty() || s.name.find_first_of("/ \t") != std::string::npos)
    fail(file, root["scenario"], "the scenario's name must be a non-empty word");
  if (root["description"]) s.description = text(file, root["description"], "description");
  s.run_dir = root["run_dir"] ? expand(text(file, root["run_dir"], "run_dir"), s.dir, bin_dir)
                              : kDefaultRunDir;
}

void parse_dds(const std::string& file, const YAML::Node& root, Scenario& s) {
  if (const auto d = root["dds"]) {
    y::check_keys<ScenarioError>(file, d, {"domain", "transport"}, "dds");
    if (d["domain"]) {
      const double x = y::number<ScenarioError>(file, d["domain"], "dds.domain");
      if (x < 0 || x > kMaxDomain || x != static_cast<int>(x))
        fail(file, d["domain"], fmt::format("dds.domain must be 0..{}", kMaxDomain));
      s.dds.domain = static_cast<int>(x);
    }
    if (d["transport"]) {
      s.dds.transport = text(file, d["transport"], "dds.transport");
      if (!valid_transport(s.dds.transport)) fail(file, d["transport"], kTransportsHelp);
    }
  }
}

// The hosts (none: localhost), with addresses on every one or none.
void parse_hosts(const std::string& file, const YAML::Node& root, Scenario& s) {
  if (const auto h = root["hosts"]) {
    if (!h.IsMap() || h.size() == 0) fail(file, h, "hosts must be a map of host names");
    for (const auto& kv : h) {
      Host x;
      x.name = kv.first.as<std::string>();
      x.line = kv.first.Mark().line + 1;
      if (kv.second && !kv.second.IsNull()) {
        y::check_keys<ScenarioError>(file, kv.second, {"address"}, "host '" + x.name + "'");
        if (kv.second["address"]) x.address = text(file, kv.second["address"], "address");
      }
      s.hosts.push_back(x);
    }
    const bool any = std::any_of(s.hosts.begin(), s.hosts.end(),
                                 [](const Host& x) { return !x.address.empty(); });
    const bool all = std::all_of(s.hosts.begin(), s.hosts.end(),
                                 [](const Host& x) { return !x.address.empty(); });
    if (any != all) fail(file, h, "give every host an address, or none (a single-host scenario)");
    s.dds.multi_host = all;
    if (all && s.dds.transport == "shm")
      fail(file, h, "hosts with addresses need UDP (dds.transport: shm,udp)");
  } else {
    s.hosts.push_back({"localhost", "", 0});
  }
}

// Restart bounds (issue 25): a backoff of 1e-9 s restarted a component 151 times in 8 s, one of
// 1e308 s overflowed the clock. 0.1 s is ten times a process start; an hour is as long as anyone
// waits; 1000 restarts at the longest backoff span weeks.
constexpr double kMinBackoffS = 0.1, kMaxBackoffS = 3600.0;
constexpr int kMaxRestarts = 1000;

// How a component restarts: the policy, its limit and its backoff.
void parse_restart_policy(const std::string& file, const YAML::Node& n, Component& c) {
  if (n["restart"])
    c.restart = parse_restart(file, n["restart"]);
  else if (c.task)
    c.restart = Restart::never;
  if (n["max_restarts"]) {
    const double x = y::number<ScenarioError>(file, n["max_restarts"], "max_restarts");
    if (x < 0 || x > kMaxRestarts || x != std::floor(x))
      fail(file, n["max_restarts"],
           fmt::format("max_restarts must be a whole number from 0 to {}", kMaxRestarts));
    c.max_restarts = static_cast<int>(x);
  }
  if (n["backoff_s"]) {
    const auto b = n["backoff_s"];
    if (!b.IsSequence() || b.size() != 2)
      fail(file, b, "backoff_s must be [initial, max] in seconds");
    const double lo = y::number<ScenarioError>(file, b[0], "backoff_s"),
                 hi = y::number<ScenarioError>(file, b[1], "backoff_s");
    if (!(lo >= kMinBackoffS && hi >= lo && hi <= kMaxBackoffS))
      fail(file, b,
           fmt::format("backoff_s must be [initial, max] with {} <= initial <= max <= {} s",
                       kMinBackoffS, kMaxBackoffS));
    c.backoff_initial = std::chrono::milliseconds(static_cast<int64_t>(lo * 1000));
    c.backoff_max = std::chrono::milliseconds(static_cast<int64_t>(hi * 1000));
  }
}

// One entry of `components:` (nodes: the entries before it, for duplicate names).
Component parse_component(const std::string& file, const YAML::Node& n, const Scenario& s,
                          const std::string& bin_dir, NodesByName& nodes) {
  Component c;
  c.line = n.Mark().line + 1;
  if (!n["name"]) fail(file, n, "a component needs a name");
  c.name = text(file, n["name"], "name");
  if (c.name.empty() || c.name.find_first_of("/ \t") != std::string::npos)
    fail(file, n["name"], "a component's name must be a non-empty word");
  if (nodes.count(c.name))
    fail(file, n["name"],
         fmt::format("duplicate component name '{}' (also on line {})", c.name,
                     nodes.at(c.name).Mark().line + 1));
  nodes.emplace(c.name, n);
  if (!n["executable"]) fail(file, n, fmt::format("component '{}' needs an executable", c.name));
  c.executable = expand(text(file, n["executable"], "executable"), s.dir, bin_dir);
  c.path = resolve_executable(c.executable, s.dir, bin_dir);
  if (c.path.empty())
    fail(file, n["executable"],
         fmt::format("component '{}': executable '{}' not found (nor executable) in {} or on PATH",
                     c.name, c.executable, bin_dir.empty() ? "the build" : bin_dir));
  c.host = n["host"] ? text(file, n["host"], "host") : s.hosts.front().name;
  if (!s.host(c.host))
    fail(file, n["host"] ? n["host"] : n,
         fmt::format("component '{}': no host '{}' in hosts", c.name, c.host));
  if (n["params"]) {
    c.params = scalar_map(file, n["params"], "params");
    for (auto& [k, v] : c.params) v = expand(v, s.dir, bin_dir);
  }
  if (n["params_file"]) {
    const auto f = expand(text(file, n["params_file"], "params_file"), s.dir, bin_dir);
    const fs::path p = fs::path(f).is_absolute() ? fs::path(f) : fs::path(s.dir) / f;
    if (!fs::is_regular_file(p))
      fail(file, n["params_file"], fmt::format("params_file '{}' not found", p.string()));
    c.params_file = p.lexically_normal().string();
  }
  if (n["args"]) {
    c.args = texts(file, n["args"], "args");
    for (auto& a : c.args) a = expand(a, s.dir, bin_dir);
  }
  if (n["env"]) c.env = scalar_map(file, n["env"], "env");
  if (n["after"]) c.after = texts(file, n["after"], "after");
  if (n["task"]) c.task = y::boolean<ScenarioError>(file, n["task"], "task");
  if (n["ends_scenario"])
    c.ends_scenario = y::boolean<ScenarioError>(file, n["ends_scenario"], "ends_scenario");
  if (n["required"]) c.required = y::boolean<ScenarioError>(file, n["required"], "required");
  parse_restart_policy(file, n, c);
  return c;
}

// Dependencies: known names, tasks waited for on their own host (a task has no heartbeat).
void check_dependencies(const std::string& file, const std::vector<Component>& in_file,
                        const NodesByName& nodes) {
  for (const auto& c : in_file) {
    const auto& n = nodes.at(c.name);
    for (const auto& a : c.after) {
      const auto it = std::find_if(in_file.begin(), in_file.end(),
                                   [&](const Component& x) { return x.name == a; });
      if (it == in_file.end())
        fail(file, n["after"], fmt::format("component '{}' waits for unknown '{}'", c.name, a));
      if (a == c.name)
        fail(file, n["after"], fmt::format("component '{}' waits for itself", c.name));
      if (it->task && it->host != c.host)
        fail(file, n["after"],
             fmt::format("component '{}' waits for task '{}' of another host (a task's end is seen "
                         "only on its own host)",
                         c.name, a));
    }
  }
}

// A start order without cycles (depth-first, the file's order among equals).
std::vector<Component> start_order(const std::string& file, const std::vector<Component>& in_file,
                                   const NodesByName& nodes) {
  std::vector<Component> out;
  std::map<std::string, int> mark;  // 0 new, 1 on the path, 2 done
  std::vector<std::string> path;
  std::function<void(const Component&)> visit = [&](const Component& c) {
    if (mark[c.name] == 2) return;
    if (mark[c.name] == 1) {
      const auto from = std::find(path.begin(), path.end(), c.name);
      std::vector<std::string> cycle(from, path.end());
      cycle.push_back(c.name);
      fail(file, nodes.at(c.name), fmt::format("dependency cycle: {}", fmt::join(cycle, " -> ")));
    }
    mark[c.name] = 1;
    path.push_back(c.name);
    for (const auto& a : c.after)
      visit(*std::find_if(in_file.begin(), in_file.end(),
                          [&](const Component& x) { return x.name == a; }));
    path.pop_back();
    mark[c.name] = 2;
    out.push_back(c);
  };
  for (const auto& c : in_file) visit(c);
  return out;
}

// The `record:` block (issue 20): an `afford record` of the topics it names, as a task named
// "record" on the first host, which runs until the scenario stops. It writes <run
// folder>/recording.mcap (AFFORD_RUN_DIR), or a new file in `folder`. Not required (the scenario
// goes on without its recording), never restarted (a restart would begin a new file), stopped with
// the scenario (SIGTERM: the file is closed whole).
void parse_record(const std::string& file, const YAML::Node& root, const Scenario& s,
                  const std::string& bin_dir, NodesByName& nodes, std::vector<Component>& out) {
  const auto r = root["record"];
  if (!r) return;
  if (!r.IsMap())
    fail(file, r, "record must be a map: {topics: [...] | all: true, exclude, folder}");
  y::check_keys<ScenarioError>(file, r, {"topics", "all", "exclude", "folder", "compression"},
                               "record");
  YAML::Node args;
  args.push_back("record");
  const bool all = r["all"] && y::boolean<ScenarioError>(file, r["all"], "record.all");
  if (all) args.push_back("--all");
  if (r["topics"]) {
    if (!r["topics"].IsSequence() || r["topics"].size() == 0)
      fail(file, r["topics"], "record.topics must be a list of topics");
    for (const auto& t : r["topics"]) args.push_back(text(file, t, "record.topics"));
  }
  if (!all && !r["topics"]) fail(file, r, "record needs topics: [...] or all: true");
  for (const char* key : {"exclude", "folder", "compression"}) {
    if (!r[key]) continue;
    const std::string v = text(file, r[key], std::string("record.") + key);
    args.push_back(std::string("--") + key);
    args.push_back(std::string(key) == "folder" ? expand(v, s.dir, bin_dir) : v);
  }
  YAML::Node c;
  c["name"] = "record";
  c["executable"] = "afford";
  c["args"] = args;
  c["task"] = true;  // a tool's command line (no --name), and no heartbeat to wait for
  c["required"] = false;
  c["restart"] = "never";
  if (nodes.count("record"))
    fail(file, r,
         fmt::format("record: a component is named 'record' already (line {})",
                     nodes.at("record").Mark().line + 1));
  out.push_back(parse_component(file, c, s, bin_dir, nodes));
  out.back().line = r.Mark().line + 1;
}

}  // namespace

Scenario Scenario::load(const std::string& file, const std::string& bin_dir) {
  const auto root =
      y::parse_text<ScenarioError>(y::read_text<ScenarioError>(file, "scenario"), file);
  if (!root || !root.IsMap()) throw ScenarioError(file + ": a scenario must be a YAML map");
  y::check_keys<ScenarioError>(
      file, root, {"scenario", "description", "dds", "hosts", "components", "run_dir", "record"},
      "the scenario");
  Scenario s;
  s.file = file;
  s.dir = fs::absolute(fs::path(file)).parent_path().lexically_normal().string();
  parse_header(file, root, bin_dir, s);
  parse_dds(file, root, s);
  parse_hosts(file, root, s);
  const auto comps = root["components"];
  if (!comps || !comps.IsSequence() || comps.size() == 0)
    throw ScenarioError(file + ": the scenario needs a list of components");
  NodesByName nodes;
  std::vector<Component> in_file;
  for (const auto& n : comps) {
    y::check_keys<ScenarioError>(
        file, n,
        {"name", "executable", "host", "params", "params_file", "args", "env", "after", "task",
         "restart", "max_restarts", "backoff_s", "ends_scenario", "required"},
        "a component");
    in_file.push_back(parse_component(file, n, s, bin_dir, nodes));
  }
  parse_record(file, root, s, bin_dir, nodes, in_file);
  check_dependencies(file, in_file, nodes);
  s.components = start_order(file, in_file, nodes);
  return s;
}

const Component* Scenario::find(const std::string& name) const {
  for (const auto& c : components)
    if (c.name == name) return &c;
  return nullptr;
}

const Host* Scenario::host(const std::string& name) const {
  for (const auto& h : hosts)
    if (h.name == name) return &h;
  return nullptr;
}

std::vector<const Component*> Scenario::on_host(const std::string& h) const {
  std::vector<const Component*> out;
  for (const auto& c : components)
    if (c.host == h) out.push_back(&c);
  return out;
}

std::map<std::string, std::string> Scenario::environment(const Component& c) const {
  std::map<std::string, std::string> env = c.env;
  if (dds.domain) env["AFFORD_DOMAIN"] = std::to_string(*dds.domain);
  env["AFFORD_TRANSPORT"] = dds.transport;
  if (dds.multi_host) {
    // UDP on this host's address (and loopback for the local tools); discovery by unicast to every
    // host, so nothing multicasts out of other interfaces.
    env["AFFORD_INTERFACES"] = host(c.host)->address + ",127.0.0.1";
    std::vector<std::string> peers;
    for (const auto& h : hosts) peers.push_back(h.address);
    env["AFFORD_PEERS"] = fmt::format("{}", fmt::join(peers, ","));
  }
  return env;
}

}  // namespace afford::scenario
