#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford play FILE.mcap [--rate X] [--loop] [--start S] [--topics ...] [--remap A:=B]
/// [--wait S]`: republishes a recording's samples with their recorded timing (scaled by --rate)
/// and each channel's recorded QoS, decoded by the project's types (docs/recording.md). The
/// callback stores the exit code in rc.
void add_play_command(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain);
}  // namespace afford::cli
