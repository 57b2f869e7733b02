#include <afford/core/shm_cleanup.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

namespace afford::shm {
namespace {

namespace fs = std::filesystem;

// True when some living process holds the lock file locked (or it cannot be checked: then the
// files are kept, never removed on a guess).
bool locked(const fs::path& lock_file) {
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return true;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // also releases our lock, if we got it
  return held;
}

bool young(const fs::path& f, std::chrono::milliseconds min_age) {
  struct stat st {};
  if (::stat(f.c_str(), &st) != 0) return true;
  const auto mtime = std::chrono::system_clock::from_time_t(st.st_mtim.tv_sec) +
                     std::chrono::nanoseconds(st.st_mtim.tv_nsec);
  return std::chrono::system_clock::now() - mtime < min_age;
}

// Every file of `dir` some living process has mapped (/proc/*/maps). Fast DDS maps its segments,
// ports and the ports' semaphores while it uses them, so an unmapped one has no user. Processes
// whose maps cannot be read (another user's without privileges; a container's init) are taken
// not to use Fast DDS: run as the user of the components, or as root.
std::set<std::string> mapped_files(const fs::path& dir, bool own_maps) {
  const std::string self = std::to_string(::getpid());
  std::set<std::string> out;
  std::error_code ec;
  const std::string prefix = fs::weakly_canonical(dir, ec).string() + "/";
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    const auto name = p.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos || (!own_maps && name == self))
      continue;
    std::ifstream maps(p.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(prefix);
      if (at == std::string::npos) continue;
      auto file = line.substr(at + prefix.size());
      if (const auto sp = file.find(' '); sp != std::string::npos) file.resize(sp);  // " (deleted)"
      out.insert(file);
    }
  }
  return out;
}

}  // namespace

CleanReport clean_stale(const std::string& dir, std::chrono::milliseconds min_age, bool own_maps,
                        bool dry_run) {
  // Names as Fast DDS 2.9 makes them: segment "fastrtps_<16 hex>" with lock "_el"; port
  // "fastrtps_port<N>" (lock "_el" / "_sl" where it has one) with semaphore
  // "sem.fastrtps_port<N>_mutex"; data-sharing pools "fast_datasharing_*".
  static const std::regex base_re(
      "^(fastrtps_[0-9a-z]{16}|fastrtps_port[0-9]{1,5}|fast_datasharing_.+)$");
  static const std::regex lock_re("^(fastrtps_[0-9a-z]{16}|fastrtps_port[0-9]{1,5})_(el|sl)$");
  static const std::regex sem_re("^sem\\.(fastrtps_port[0-9]{1,5})_mutex$");
  CleanReport report;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return report;
  const auto mapped = mapped_files(dir, own_maps);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.insert(e.path().filename().string());
  const fs::path d(dir);
  const auto locked_by_owner = [&](const std::string& base) {
    for (const char* suffix : {"_el", "_sl"}) {
      if (!names.count(base + suffix)) continue;
      // A lock file just made: its process may take the lock a moment later.
      if (young(d / (base + suffix), min_age) || locked(d / (base + suffix))) return true;
    }
    return false;
  };
  const auto remove = [&](const std::string& f) {
    std::error_code size_ec;
    const uintmax_t bytes = fs::file_size(d / f, size_ec);
    if (dry_run ? fs::exists(d / f, ec) : fs::remove(d / f, ec)) {
      report.removed.push_back(f);
      if (!size_ec) report.removed_bytes += bytes;
    }
  };
  std::smatch m;
  for (const auto& name : names) {
    if (std::regex_match(name, base_re)) {
      const bool in_use = young(d / name, min_age) || mapped.count(name) || locked_by_owner(name);
      if (in_use) {
        ++report.segments_in_use;
        continue;
      }
      remove(name);
      for (const char* suffix : {"_el", "_sl"})
        if (names.count(name + suffix)) remove(name + suffix);
    } else if (std::regex_match(name, m, lock_re)) {
      // A lock whose segment is gone (removed above, or never made): unlocked ones go.
      if (!names.count(m[1].str()) && !young(d / name, min_age) && !locked(d / name)) remove(name);
    } else if (std::regex_match(name, m, sem_re)) {
      // A port's semaphore: goes with its port, when no one maps it.
      // (A dry run leaves the port there: it counts as gone when this pass would remove it.)
      const bool port_gone = std::find(report.removed.begin(), report.removed.end(), m[1].str()) !=
                                 report.removed.end() ||
                             !fs::exists(d / m[1].str());
      if (port_gone && !mapped.count(name) && !young(d / name, min_age)) remove(name);
    }
  }
  return report;
}

std::optional<uint64_t> available_bytes(const std::string& dir) {
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) return std::nullopt;
  return static_cast<uint64_t>(st.f_bavail) * st.f_frsize;
}

}  // namespace afford::shm
