#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford component describe NAME` under `component`: a running component's heartbeat,
/// parameters, topics and services; the callback stores the exit code in rc.
void add_describe_command(CLI::App& component, int& rc, const std::atomic<bool>& stop,
                          const int& domain);
}  // namespace afford::cli
