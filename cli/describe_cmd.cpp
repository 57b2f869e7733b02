// `afford component describe NAME`: one running component as the domain sees it — its heartbeat,
// the parameters it declared (afford/system/parameters: value, type, whether given, what it is),
// the topics it publishes and subscribes to, the services it serves and calls (DDS discovery of
// its participant's endpoints).
#include "describe_cmd.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <afford/core/component.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/monitor.hpp>
#include <afford/core/service.hpp>
#include <afford/msg/system_traits.hpp>

#include "cli_node.hpp"
#include "suggest.hpp"
#include "validators.hpp"

namespace afford::cli {
namespace {

struct DescribeArgs {
  std::string name;
  double wait_s = 5.0;
  bool json = false;
};

// What a component's endpoints say about it: topics by direction, services by role.
struct Interfaces {
  std::map<std::string, std::string> publishes, subscribes;  // topic -> type
  std::set<std::string> serves, calls;
};

// A service NAME is NAME/request and NAME/reply: its server reads the request, its client writes
// it.
std::optional<std::string> service_of(const std::string& topic) {
  const std::string suffix = "/request";
  if (topic.size() <= suffix.size() || !topic.ends_with(suffix)) return std::nullopt;
  return topic.substr(0, topic.size() - suffix.size());
}

Interfaces interfaces_of(const Node& node, const Guid& participant) {
  std::vector<EndpointInfo> mine;
  for (const auto& e : node.endpoints())
    if (same_participant(e.guid, participant)) mine.push_back(e);
  Interfaces out;
  for (const auto& e : mine)
    if (const auto s = service_of(e.topic)) (e.is_writer ? out.calls : out.serves).insert(*s);
  const auto is_reply = [&](const std::string& topic) {
    for (const auto* services : {&out.serves, &out.calls})
      for (const auto& s : *services)
        if (topic == service_reply_topic(s)) return true;
    return false;
  };
  for (const auto& e : mine)
    if (!service_of(e.topic) && !is_reply(e.topic))
      (e.is_writer ? out.publishes : out.subscribes)[e.topic] = e.type;
  return out;
}

}  // namespace

nlohmann::ordered_json parameter_json(const msg::Parameter& p) {
  return {{"name", p.name()},
          {"type", p.type()},
          {"value", p.value()},
          {"default", p.default_value()},
          {"range", p.range()},
          {"runtime", p.runtime()},
          {"from_default", p.from_default()},
          {"description", p.description()}};
}

std::optional<msg::ParameterSet> parameters_of(
    Node& node, const std::string& name, double wait_s, const std::atomic<bool>& stop,
    const std::function<bool(const msg::ParameterSet&)>& until) {
  std::mutex m;
  std::condition_variable cv;
  std::optional<msg::ParameterSet> got;
  auto sub = node.subscribe<msg::ParameterSet>(
      kParametersTopic,
      [&](const msg::ParameterSet& p) {
        if (p.component_name() != name) return;
        std::lock_guard lock(m);
        got = p;
        cv.notify_all();
      },
      Qos::state());
  std::unique_lock lock(m);
  wait_until(cv, lock, wait_s, stop, [&] { return got && (!until || until(*got)); });
  return got;
}

namespace {

void print_text(const msg::ComponentStatus& s, const std::optional<msg::ParameterSet>& params,
                const Interfaces& io) {
  fmt::print("{} ({}) on host {}, pid {}: {}, up {:.1f} s{}\n", s.name(), s.kind(), s.host(),
             s.pid(), to_string(s.state()), s.uptime_s(),
             s.last_error().empty() ? "" : ", last error: " + s.last_error());
  if (!params) {
    fmt::print("parameters: none published (not an afford component, or still configuring)\n");
  } else {
    fmt::print("parameters{}:\n", params->source_file().empty()
                                      ? std::string()
                                      : fmt::format(" (file {})", params->source_file()));
    for (const auto& p : params->parameters())
      fmt::print("  {} = {}{}  ({}, default {}{}{})\n      {}\n", p.name(), p.value(),
                 p.from_default() ? "" : " [given]", p.type(), p.default_value(),
                 p.range().empty() ? "" : ", " + p.range(),
                 p.runtime() ? ", changeable at run time" : "", p.description());
  }
  const auto topics = [](const char* what, const std::map<std::string, std::string>& t) {
    fmt::print("{}:{}\n", what, t.empty() ? " none" : "");
    for (const auto& [topic, type] : t) fmt::print("  {:<40} {}\n", topic, type);
  };
  topics("publishes", io.publishes);
  topics("subscribes to", io.subscribes);
  fmt::print("serves: {}\n",
             io.serves.empty() ? "none" : fmt::format("{}", fmt::join(io.serves, ", ")));
  fmt::print("calls: {}\n",
             io.calls.empty() ? "none" : fmt::format("{}", fmt::join(io.calls, ", ")));
}

void print_json(const msg::ComponentStatus& s, const std::optional<msg::ParameterSet>& params,
                const Interfaces& io) {
  nlohmann::ordered_json j{{"name", s.name()},
                           {"kind", s.kind()},
                           {"host", s.host()},
                           {"pid", s.pid()},
                           {"state", to_string(s.state())},
                           {"uptime_s", s.uptime_s()},
                           {"last_error", s.last_error()}};
  j["parameters"] = nlohmann::json::array();
  if (params)
    for (const auto& p : params->parameters()) j["parameters"].push_back(parameter_json(p));
  j["publishes"] = io.publishes;
  j["subscribes"] = io.subscribes;
  j["serves"] = io.serves;
  j["calls"] = io.calls;
  std::cout << j.dump() << "\n";
}

int describe(const DescribeArgs& a, int domain, const std::atomic<bool>& stop) {
  Node node(cli_node_options(domain));
  ComponentMonitor mon(node);
  const auto census =
      take_census(node, mon, std::chrono::milliseconds(static_cast<int>(a.wait_s * 1000)),
                  [&] { return stop.load(); });
  std::vector<std::string> names;
  const msg::ComponentStatus* status = nullptr;
  for (const auto& e : census.entries) {
    names.push_back(e.status.name());
    if (e.status.name() == a.name && e.liveness == ComponentMonitor::Liveness::alive)
      status = &e.status;
  }
  if (!status) {
    const auto near = nearest(a.name, names);
    std::fprintf(
        stderr, "afford component describe: no live component '%s' on domain %d%s\n",
        a.name.c_str(), node.domain_id(),
        near.empty() ? "" : fmt::format(" (did you mean '{}'?)", fmt::join(near, "', '")).c_str());
    return kExitUnavailable;
  }
  std::optional<Guid> guid;
  for (const auto& p : discovered_participants(node))
    if (p.name == a.name) guid = p.guid;
  const auto params = parameters_of(node, a.name, a.wait_s, stop);
  const Interfaces io = guid ? interfaces_of(node, *guid) : Interfaces{};
  (a.json ? print_json : print_text)(*status, params, io);
  return kExitOk;
}

}  // namespace

void add_describe_command(CLI::App& component, int& rc, const std::atomic<bool>& stop,
                          const int& domain) {
  auto a = std::make_shared<DescribeArgs>();
  auto* d = component.add_subcommand("describe",
                                     "one running component: its parameters, topics and services");
  d->add_option("name", a->name, "the component's instance name (afford component list)")
      ->required();
  d->add_option("--wait", a->wait_s, "at most this many seconds for discovery to settle")
      ->check(kSeconds)
      ->capture_default_str();
  d->add_flag("--json", a->json, "one JSON object");
  d->callback([a, &rc, &stop, &domain] { rc = describe(*a, domain, stop); });
}

}  // namespace afford::cli
