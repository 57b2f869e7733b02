// `afford param get|set`: a running component's parameters as ROS 2's `ros2 param` shows them.
// get reads the component's ParameterSet (afford/system/parameters), so it shows every parameter;
// set calls the component's parameter service (parameter_service_name), which changes only those
// the component declared runtime and checks the value as at start.
#include "param_cmd.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <afford/core/component.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/service.hpp>

#include "cli_node.hpp"
#include "describe_cmd.hpp"
#include "suggest.hpp"
#include "validators.hpp"

namespace afford::cli {
namespace {

struct ParamArgs {
  std::string component, name, value;
  double wait_s = 5.0;
  double timeout_s = 10.0;
  bool json = false;
};

// The parameter `name` of the set; nullptr (and a message with the nearest names) when it has none.
const msg::Parameter* find_parameter(const msg::ParameterSet& set, const std::string& name) {
  std::vector<std::string> names;
  for (const auto& p : set.parameters()) {
    if (p.name() == name) return &p;
    names.push_back(p.name());
  }
  const auto near = nearest(name, names);
  std::fprintf(stderr, "afford param: '%s' has no parameter '%s'%s\n", set.component_name().c_str(),
               name.c_str(),
               near.empty()
                   ? "; afford param get COMPONENT lists them"
                   : fmt::format(" (did you mean '{}'?)", fmt::join(near, "', '")).c_str());
  return nullptr;
}

int get(const ParamArgs& a, int domain, const std::atomic<bool>& stop) {
  Node node(cli_node_options(domain));
  const auto set = parameters_of(node, a.component, a.wait_s, stop);
  if (!set) {
    std::fprintf(stderr,
                 "afford param get: no parameters of '%s' on domain %d within %.1f s (is it "
                 "running? afford component list)\n",
                 a.component.c_str(), node.domain_id(), a.wait_s);
    return kExitUnavailable;
  }
  if (a.name.empty()) {
    for (const auto& p : set->parameters()) {
      if (a.json)
        std::cout << parameter_json(p).dump() << "\n";
      else
        fmt::print("{}: {}{}\n", p.name(), p.value(), p.runtime() ? "  (runtime)" : "");
    }
    return kExitOk;
  }
  const auto* p = find_parameter(*set, a.name);
  if (!p) return kExitUsage;
  if (a.json)
    std::cout << parameter_json(*p).dump() << "\n";
  else
    fmt::print("{}\n", p->value());
  return kExitOk;
}

int set(const ParamArgs& a, int domain) {
  Node node(cli_node_options(domain));
  ServiceClient<msg::ParameterSetRequest, msg::ParameterSetReply> client(
      node, parameter_service_name(a.component));
  msg::ParameterSetRequest req;
  req.name(a.name);
  req.value(a.value);
  const auto r = client.call(req, std::chrono::milliseconds(static_cast<int>(a.timeout_s * 1e3)));
  if (r.status == CallStatus::no_server) {
    std::fprintf(stderr,
                 "afford param set: no component '%s' on domain %d within %.1f s (is it running? "
                 "afford component list)\n",
                 a.component.c_str(), node.domain_id(), a.timeout_s);
    return kExitUnavailable;
  }
  if (r.status == CallStatus::bad_request) {
    std::fprintf(stderr, "afford param set: %s: %s\n", a.component.c_str(), r.error.c_str());
    return kExitUsage;
  }
  if (!r.ok()) {
    std::fprintf(stderr, "afford param set: %s: %s%s%s\n", a.component.c_str(), to_string(r.status),
                 r.error.empty() ? "" : ": ", r.error.c_str());
    return kExitFailure;
  }
  const auto& p = r.reply.parameter();
  if (a.json)
    std::cout << parameter_json(p).dump() << "\n";
  else
    fmt::print("{}: {} = {} (was {})\n", a.component, p.name(), p.value(),
               r.reply.previous_value());
  return kExitOk;
}

}  // namespace

void add_param_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain) {
  auto a = std::make_shared<ParamArgs>();
  auto* param = app.add_subcommand("param", "a running component's parameters: get, set");
  param->require_subcommand(1);
  auto* g = param->add_subcommand("get", "a parameter's value (all of them without NAME)");
  g->add_option("component", a->component, "the component's instance name")->required();
  g->add_option("name", a->name, "the parameter (dotted path, e.g. segmentation.cell_px)");
  g->add_option("--wait", a->wait_s, "at most this many seconds for its parameters")
      ->check(kSeconds)
      ->capture_default_str();
  g->add_flag("--json", a->json, "with type, default, range and whether it is runtime");
  g->callback([a, &rc, &stop, &domain] { rc = get(*a, domain, stop); });
  auto* s = param->add_subcommand(
      "set", "change a runtime parameter (afford component describe marks them)");
  s->add_option("component", a->component, "the component's instance name")->required();
  s->add_option("name", a->name, "the parameter")->required();
  s->add_option("value", a->value, "its new value in YAML (2.5, true, [1, 2, 3], text)")
      ->required();
  s->add_option("--timeout", a->timeout_s, "at most this many seconds for the component's reply")
      ->check(kSeconds)
      ->capture_default_str();
  s->add_flag("--json", a->json, "the changed parameter as one JSON object");
  s->callback([a, &rc, &domain] { rc = set(*a, domain); });
}

}  // namespace afford::cli
