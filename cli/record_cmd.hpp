#pragma once
#include <atomic>

#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford record [-o FILE.mcap] [--all | TOPIC...] [--exclude REGEX] [--duration S]
/// [--max-size MB]`: the chosen topics' samples as they were sent (their CDR bytes, the publish and
/// receive times) into an MCAP file, each channel with its type's self-contained IDL as schema and
/// its writer's QoS as metadata (docs/recording.md). Topics that appear later are picked up. It
/// stops on Ctrl-C or SIGTERM, after --duration, at --max-size, or when the disk is full (exit 73,
/// the file keeps every complete chunk). The callback stores the exit code in rc.
void add_record_command(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain);
}  // namespace afford::cli
