#pragma once
#include <atomic>
#include <string>

#include <CLI/CLI.hpp>

namespace afford::cli {

/// `afford snapshot URL|SCENARIO --view NAME -o FILE.png`: afford-viewer's 3D view as a PNG, from
/// headless Chromium (docs/viewer.md).
void add_snapshot_command(CLI::App& app, int& rc, const std::atomic<bool>& stop,
                          const std::string& bin_dir);

}  // namespace afford::cli
