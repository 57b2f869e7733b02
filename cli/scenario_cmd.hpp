#pragma once
#include <atomic>
#include <string>

#include <CLI/CLI.hpp>

#include <afford/scenario/scenario.hpp>

namespace afford::cli {
/// The host a command acts for: `given` (--host), else the scenario's only one, else the one named
/// like this machine; a ScenarioError otherwise.
std::string pick_host(const scenario::Scenario& s, const std::string& given);
/// Adds `afford scenario install FILE [--host NAME] [-o DIR]` (scenario_install.cpp).
void add_scenario_install_command(CLI::App& scenario_app, int& rc, const std::string& bin_dir);
/// The folder of the running executable (where afford's components are built or installed).
std::string own_bin_dir();
/// Adds `afford scenario start|stop|status FILE [--host NAME]`; the callbacks store the exit code
/// in rc; stop (Ctrl-C, SIGTERM) ends a running `start` cleanly.
void add_scenario_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop,
                           const std::string& bin_dir);
}  // namespace afford::cli
