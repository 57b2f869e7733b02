#pragma once
#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford ik solve`; its callback stores the exit code in rc.
void add_ik_commands(CLI::App& app, int& rc);
}  // namespace afford::cli
