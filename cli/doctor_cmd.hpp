#pragma once
#include <CLI/CLI.hpp>

namespace afford::cli {
/// Adds `afford doctor [--clean]`: what stands in a component's way on this machine, each line
/// "ok", "warn" or "FAIL" with what to do: the DDS environment (AFFORD_DOMAIN, the transports),
/// /dev/shm's room for a participant's segment and the files dead processes left there (--clean
/// removes them; a living process's are never touched), and the installed data (robot models).
/// The callback stores the exit code in rc: 0 when nothing failed, 1 otherwise.
void add_doctor_command(CLI::App& app, int& rc);
}  // namespace afford::cli
