#include <afford/core/shm_cleanup.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <regex>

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

}  // namespace

CleanReport clean_stale(const std::string& dir, std::chrono::milliseconds min_age) {
  // Names as Fast DDS 2.9 makes them (and as /usr/share/fastdds/shm/clean.py matches them):
  // segment "fastrtps_<16 hex>" + "_el"; port "fastrtps_port<N>" + "_el" or "_sl" +
  // "sem.<port>_mutex".
  static const std::regex segment_lock("^fastrtps_[0-9a-z]{16}_el$");
  static const std::regex port_lock("^fastrtps_port[0-9]{1,5}_(el|sl)$");
  CleanReport report;
  std::error_code ec;
  std::vector<fs::path> locks;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const auto name = entry.path().filename().string();
    if (std::regex_match(name, segment_lock) || std::regex_match(name, port_lock))
      locks.push_back(entry.path());
  }
  for (const auto& lock : locks) {
    if (young(lock, min_age) || locked(lock)) {
      ++report.segments_in_use;
      continue;
    }
    const auto name = lock.filename().string();
    const auto base = name.substr(0, name.size() - 3);  // without "_el" / "_sl"
    std::vector<std::string> files = {base, name};
    if (base.rfind("fastrtps_port", 0) == 0) files.push_back("sem." + base + "_mutex");
    for (const auto& f : files)
      if (fs::remove(fs::path(dir) / f, ec)) report.removed.push_back(f);
  }
  return report;
}

}  // namespace afford::shm
