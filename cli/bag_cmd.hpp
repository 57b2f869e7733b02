#pragma once
#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford bag info FILE [--json]` (topics, types, counts, duration, rates, size of an MCAP
/// recording; a file cut short is scanned up to where it stops, and the command says so and exits
/// 78) and `afford bag recover IN [-o OUT]` (rewrites a recording cut short, e.g. by SIGKILL, as a
/// whole file with its index; docs/recording.md). The callbacks store the exit code in rc.
void add_bag_commands(CLI::App& app, int& rc);
}  // namespace afford::cli
