#pragma once
#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford perceive` and `afford sim render|info`; their callbacks store the exit code in rc.
void add_perception_commands(CLI::App& app, int& rc);
}  // namespace afford::cli
