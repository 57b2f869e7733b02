#include <afford/scenario/systemd.hpp>

#include <fmt/format.h>

namespace afford::scenario {
namespace {

// Seconds systemd waits after SIGTERM before it kills what is left: the launcher's own stop gives
// each component 5 s of grace (supervisor.cpp) and stops them in reverse order, a few at once.
constexpr int kStopTimeoutS = 30;
// Seconds between a failed launcher's end and its restart.
constexpr int kRestartDelayS = 5;

std::string unit_description(const Scenario& s, const std::string& host) {
  std::string d = "afford scenario " + s.name;
  if (s.hosts.size() > 1) d += " (host " + host + ")";
  if (!s.description.empty()) d += ": " + s.description;
  return d;
}

std::string environment_lines(const Scenario& s, const UnitOptions& o) {
  std::string out;
  if (!s.dds.domain) out += fmt::format("Environment=AFFORD_DOMAIN={}\n", o.domain.value_or(0));
  // ${cache_dir} of the scenario files: $XDG_CACHE_HOME/afford = /var/cache/afford
  // (CacheDirectory).
  out += "Environment=XDG_CACHE_HOME=%C\n";
  return out;
}

}  // namespace

std::string systemd_quote(const std::string& arg) {
  std::string q;
  for (const char c : arg) {
    if (c == '%')
      q += "%%";
    else if (c == '$')
      q += "$$";
    else if (c == '"' || c == '\\')
      q += std::string("\\") + c;
    else
      q += c;
  }
  const bool plain = !q.empty() && q.find_first_of(" \t'\"\\;") == std::string::npos;
  return plain ? q : "\"" + q + "\"";
}

std::string unit_name(const Scenario& s, const std::string& host) {
  return s.hosts.size() > 1 ? fmt::format("afford-{}-{}.service", s.name, host)
                            : fmt::format("afford-{}.service", s.name);
}

std::string systemd_unit(const Scenario& s, const UnitOptions& o) {
  // The file's run_dir wins; else the components' logs go to /var/log/afford (LogsDirectory), not
  // to a /tmp that a reboot empties.
  const std::string exec =
      fmt::format("{} scenario start {} --host {}{}", systemd_quote(o.afford_exe),
                  systemd_quote(o.scenario_file), systemd_quote(o.host),
                  s.run_dir == kDefaultRunDir ? " --run-dir %L/afford" : "");
  return fmt::format(
      "# Written by `afford scenario install`: the launcher of scenario '{name}' on this PC.\n"
      "# Enable: systemctl daemon-reload && systemctl enable --now {unit}\n"
      "# Follow: journalctl -u {unit} -f; afford scenario status {file}\n"
      "[Unit]\n"
      "Description={description}\n"
      "{documentation}"
      "Wants=network-online.target\n"
      "After=network-online.target\n\n"
      "[Service]\n"
      "Type=exec\n"
      "ExecStart={exec}\n"
      "{user}"
      "{environment}"
      "CacheDirectory=afford\n"
      "LogsDirectory=afford\n"
      "Restart=on-failure\n"
      "RestartSec={restart}s\n"
      "# Exit 64 or 78: the command line, the scenario or a parameter is wrong; a restart cannot\n"
      "# fix that.\n"
      "RestartPreventExitStatus=64 78\n"
      "KillMode=mixed\n"
      "KillSignal=SIGTERM\n"
      "TimeoutStopSec={stop}s\n"
      "StandardOutput=journal\n"
      "StandardError=journal\n"
      "SyslogIdentifier=afford-{name}\n\n"
      "[Install]\n"
      "WantedBy=multi-user.target\n",
      fmt::arg("name", s.name), fmt::arg("unit", unit_name(s, o.host)),
      fmt::arg("file", o.scenario_file), fmt::arg("description", unit_description(s, o.host)),
      fmt::arg("exec", exec),
      fmt::arg("documentation",
               o.documentation.empty() ? "" : "Documentation=file://" + o.documentation + "\n"),
      fmt::arg("user", o.user.empty() ? "" : "User=" + o.user + "\n"),
      fmt::arg("environment", environment_lines(s, o)), fmt::arg("restart", kRestartDelayS),
      fmt::arg("stop", kStopTimeoutS));
}

}  // namespace afford::scenario
