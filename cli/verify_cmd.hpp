#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford verify` (request verifications from afford-verify and print the results) and
/// `afford statechart send` (an event for running statecharts, e.g. the operator's "stop"); the
/// callbacks store the exit code in rc and end early when stop is set (Ctrl-C).
void add_verify_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain);
}  // namespace afford::cli
