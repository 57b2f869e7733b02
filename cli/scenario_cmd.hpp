#pragma once
#include <atomic>
#include <string>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// The folder of the running executable (where afford's components are built or installed).
std::string own_bin_dir();
/// Adds `afford scenario start|stop|status FILE [--host NAME]`; the callbacks store the exit code
/// in rc; stop (Ctrl-C, SIGTERM) ends a running `start` cleanly.
void add_scenario_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop,
                           const std::string& bin_dir);
}  // namespace afford::cli
