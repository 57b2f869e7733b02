// afford scenario install FILE [--host NAME] [-o DIR] [--user NAME]: a systemd unit that starts
// this host's launcher at boot (docs/scenarios.md, "Starting at boot").
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include <fmt/format.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/files.hpp>
#include <afford/scenario/systemd.hpp>

#include "scenario_cmd.hpp"

namespace afford::cli {
namespace {

namespace fs = std::filesystem;
namespace sn = afford::scenario;

struct InstallOptions {
  std::string file, host, user, out_dir = "/etc/systemd/system";
};

// AFFORD_DOMAIN of the installer, for a scenario that names no domain; nullopt: 0.
std::optional<int> installer_domain() {
  const char* d = std::getenv("AFFORD_DOMAIN");
  if (!d || !*d) return std::nullopt;
  char* end = nullptr;
  const long v = std::strtol(d, &end, 10);
  if (*end != '\0' || v < 0 || v > 232)
    throw sn::ScenarioError(fmt::format("AFFORD_DOMAIN='{}' is not a domain id in 0..232", d));
  return static_cast<int>(v);
}

sn::UnitOptions unit_options(const sn::Scenario& s, const InstallOptions& o,
                             const std::string& bin_dir) {
  sn::UnitOptions u;
  u.afford_exe = (fs::path(bin_dir) / "afford").string();
  u.scenario_file = fs::absolute(o.file).lexically_normal().string();
  u.host = pick_host(s, o.host);
  u.user = o.user;
  u.domain = installer_domain();
  const fs::path docs = fs::path(bin_dir).parent_path() / "share/doc/afford/scenarios.md";
  if (fs::exists(docs)) u.documentation = docs.string();
  return u;
}

int install(const InstallOptions& o, const std::string& bin_dir) {
  const auto s = sn::Scenario::load(o.file, bin_dir);
  const auto u = unit_options(s, o, bin_dir);
  const fs::path out = fs::path(o.out_dir) / sn::unit_name(s, u.host);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  const bool existed = fs::exists(out);
  try {
    afford::files::write_atomically(out.string(), sn::systemd_unit(s, u));
  } catch (const afford::files::FileError& e) {
    fmt::print(stderr, "afford scenario install: {}\n", e.what());
    return kExitCantCreate;
  }
  fmt::print("{} {} (scenario '{}', host '{}')\n", existed ? "replaced" : "wrote", out.string(),
             s.name, u.host);
  fmt::print("start at boot: systemctl daemon-reload && systemctl enable --now {}\n",
             out.filename().string());
  return kExitOk;
}

}  // namespace

void add_scenario_install_command(CLI::App& scenario_app, int& rc, const std::string& bin_dir) {
  auto o = std::make_shared<InstallOptions>();
  auto* c = scenario_app.add_subcommand(
      "install", "write a systemd unit that starts this host's part of the scenario at boot");
  c->add_option("file", o->file, "scenario file (YAML)")->required()->check(CLI::ExistingFile);
  c->add_option("--host", o->host,
                "which host of the scenario this PC is (default: the only one, or this machine's "
                "name)");
  c->add_option("-o,--output-dir", o->out_dir, "where the unit goes")->capture_default_str();
  c->add_option("--user", o->user, "the account the launcher runs as (default: root)");
  c->callback([o, &rc, bin_dir] {
    try {
      rc = install(*o, bin_dir);
    } catch (const sn::ScenarioError& e) {
      fmt::print(stderr, "afford scenario install: {}\n", e.what());
      rc = kExitConfig;
    }
  });
}

}  // namespace afford::cli
