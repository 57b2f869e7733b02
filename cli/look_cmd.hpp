#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford robot look` (a head scan over DDS) to the `robot` subcommand, which must exist;
/// the callback stores the exit code in rc and ends early when stop is set (Ctrl-C).
void add_look_command(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain);
}  // namespace afford::cli
