#include "doctor_cmd.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include <afford/core/data_dir.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/shm_cleanup.hpp>
#include <afford/core/transport.hpp>

namespace afford::cli {

namespace {

constexpr const char* kShmDir = "/dev/shm";
constexpr double kMiB = 1024.0 * 1024.0;

struct Findings {
  int failed = 0, warned = 0;
  void ok(const std::string& what) { fmt::print("ok    {}\n", what); }
  void warn(const std::string& what) {
    ++warned;
    fmt::print("warn  {}\n", what);
  }
  void fail(const std::string& what) {
    ++failed;
    fmt::print("FAIL  {}\n", what);
  }
};

void check_environment(Findings& f, TransportOptions& t) {
  try {
    f.ok(fmt::format("AFFORD_DOMAIN: domain {}", domain_id_from_environment()));
  } catch (const std::invalid_argument& e) {
    f.fail(e.what());
  }
  try {
    t = TransportOptions::from_environment();
    f.ok(fmt::format("transports: {}{}{}, UDP on {}", t.shm ? "shared memory" : "",
                     t.shm && t.udp ? " + " : "", t.udp ? "UDPv4" : "",
                     fmt::join(t.interfaces, ", ")));
  } catch (const std::invalid_argument& e) {
    f.fail(e.what());
  }
}

void check_shm(Findings& f, const TransportOptions& t, bool clean) {
  if (!t.shm) return;
  const auto left = shm::clean_stale(kShmDir, shm::kYoungFileAge, true, !clean);
  if (left.removed.empty()) {
    f.ok(fmt::format("{}: no files of dead processes ({} segments in use)", kShmDir,
                     left.segments_in_use));
  } else if (clean) {
    f.ok(fmt::format("{}: removed {} files of dead processes ({:.1f} MiB)", kShmDir,
                     left.removed.size(), left.removed_bytes / kMiB));
  } else {
    f.warn(
        fmt::format("{}: {} files of dead processes hold {:.1f} MiB: afford doctor --clean "
                    "removes them (any component's start does too)",
                    kShmDir, left.removed.size(), left.removed_bytes / kMiB));
  }
  const auto room = shm::available_bytes(kShmDir);
  const uint64_t need = t.shm_room_bytes();
  if (!room)
    f.fail(fmt::format("{}: cannot be examined: shared memory will fail", kShmDir));
  else if (*room < need)
    f.fail(
        fmt::format("{}: {:.1f} MiB free, a participant needs {:.1f} MiB: make it larger "
                    "(mount -o remount,size=1G {}) or set AFFORD_SHM_SEGMENT_MB lower",
                    kShmDir, *room / kMiB, need / kMiB, kShmDir));
  else
    f.ok(fmt::format("{}: {:.0f} MiB free ({} participants of {:.0f} MiB)", kShmDir, *room / kMiB,
                     *room / need, need / kMiB));
}

void check_data(Findings& f) {
  const std::filesystem::path models = data_file("components/robot/models");
  std::error_code ec;
  if (std::filesystem::is_directory(models, ec))
    f.ok(fmt::format("data: robot models in {}", models.string()));
  else
    f.warn(fmt::format("data: no robot models in {} (set AFFORD_DATA_DIR, or install afford)",
                       models.string()));
}

}  // namespace

void add_doctor_command(CLI::App& app, int& rc) {
  auto* cmd = app.add_subcommand("doctor", "check this machine for what stands in afford's way");
  auto clean = std::make_shared<bool>(false);
  cmd->add_flag("--clean", *clean, "remove the /dev/shm files that dead processes left");
  cmd->callback([&rc, clean] {
    Findings f;
    TransportOptions t;
    check_environment(f, t);
    check_shm(f, t, *clean);
    check_data(f);
    fmt::print("{} failed, {} warnings\n", f.failed, f.warned);
    rc = f.failed ? kExitFailure : kExitOk;
  });
}

}  // namespace afford::cli
