#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford reachability ...`; callbacks store the exit code in rc; `stop` is set on Ctrl-C.
void add_reachability_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop);
}  // namespace afford::cli
