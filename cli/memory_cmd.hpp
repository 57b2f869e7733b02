#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford memory list [--json]`: afford-memory's belief (the surfaces and hypotheses it
/// keeps, with their verification states), as a table or as JSON; the callback stores the exit code
/// in rc.
void add_memory_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain);
}  // namespace afford::cli
