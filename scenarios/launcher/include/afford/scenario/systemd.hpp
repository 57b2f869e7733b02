#pragma once
// A scenario started at boot: the systemd service unit that runs one host's launcher
// (`afford scenario install`). No DDS, no files: the unit's text only.
#include <optional>
#include <string>

#include <afford/scenario/scenario.hpp>

namespace afford::scenario {

struct UnitOptions {
  std::string afford_exe;     ///< absolute path of the `afford` tool the unit runs
  std::string scenario_file;  ///< absolute path of the scenario file
  std::string host;           ///< the scenario's host this PC is
  std::string user;           ///< the account it runs as ("": root)
  std::string documentation;  ///< absolute path of the installed docs/scenarios.md ("": none)
  /// AFFORD_DOMAIN for a scenario that sets no dds.domain (the installer's own, else 0).
  std::optional<int> domain;
};

/// afford-<scenario>.service; afford-<scenario>-<host>.service for a scenario of several hosts.
std::string unit_name(const Scenario& s, const std::string& host);

/// The unit: `afford scenario start FILE --host HOST` as a service after the network is up, logs
/// in the journal and the components' logs in /var/log/afford, the maps cached in
/// /var/cache/afford, restarted on failure but not after a usage or configuration error (exit 64 or
/// 78), stopped by SIGTERM (the launcher stops its components, then systemd kills what is left).
std::string systemd_unit(const Scenario& s, const UnitOptions& o);

/// One ExecStart= argument, quoted for systemd (spaces, quotes, '%' specifiers, '$' variables).
std::string systemd_quote(const std::string& arg);

}  // namespace afford::scenario
