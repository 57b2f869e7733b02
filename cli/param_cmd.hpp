#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford param get COMPONENT [NAME]` (from the component's ParameterSet) and `afford param
/// set COMPONENT NAME VALUE` (its parameter service, for the parameters it declares runtime); the
/// callbacks store the exit code in rc.
void add_param_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain);
}  // namespace afford::cli
