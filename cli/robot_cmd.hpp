#pragma once
#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford robot info|fk`; their callbacks store the exit code in rc.
void add_robot_commands(CLI::App& app, int& rc);
}  // namespace afford::cli
