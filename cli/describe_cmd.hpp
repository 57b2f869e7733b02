#pragma once
#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <afford/core/node.hpp>
#include <afford/msg/system_traits.hpp>

namespace afford::cli {
/// Adds `afford component describe NAME` under `component`: a running component's heartbeat,
/// parameters, topics and services; the callback stores the exit code in rc.
void add_describe_command(CLI::App& component, int& rc, const std::atomic<bool>& stop,
                          const int& domain);

/// A parameter as `--json` prints it (describe, param).
nlohmann::ordered_json parameter_json(const msg::Parameter& p);

/// The last ParameterSet of component `name`, waited for up to wait_s (or Ctrl-C), and, with
/// `until`, until one satisfies it (the last one seen is returned either way); nullopt: none came.
std::optional<msg::ParameterSet> parameters_of(
    Node& node, const std::string& name, double wait_s, const std::atomic<bool>& stop,
    const std::function<bool(const msg::ParameterSet&)>& until = {});
}  // namespace afford::cli
