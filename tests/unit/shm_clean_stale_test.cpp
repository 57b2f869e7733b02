// afford::shm::clean_stale: removes the Fast DDS files no living process maps or holds the lock of,
// keeps locked, mapped, young and foreign files. A temporary folder plays /dev/shm.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <afford/core/shm_cleanup.hpp>

namespace {

namespace fs = std::filesystem;

struct Dir {
  Dir() : path(fs::temp_directory_path() / ("afford-shm-test-" + std::to_string(::getpid()))) {
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
  void file(const std::string& name, bool old = true) {
    std::ofstream(path / name) << "x";
    if (old) {  // an hour ago: past any minimum age
      const timespec t[2] = {{::time(nullptr) - 3600, 0}, {::time(nullptr) - 3600, 0}};
      ::utimensat(AT_FDCWD, (path / name).c_str(), t, 0);
    }
  }
  bool has(const std::string& name) const { return fs::exists(path / name); }
  fs::path path;
};

TEST(ShmCleanup, RemovesOnlyWhatDeadOwnersLeft) {
  Dir d;
  d.file("fastrtps_0123456789abcdef");  // a dead process's segment
  d.file("fastrtps_0123456789abcdef_el");
  d.file("fastrtps_fedcba9876543210");  // a living one's
  d.file("fastrtps_fedcba9876543210_el");
  d.file("fastrtps_port7411");  // a dead port
  d.file("fastrtps_port7411_el");
  d.file("sem.fastrtps_port7411_mutex");
  d.file("fastrtps_aaaaaaaaaaaaaaaa");  // just created, not locked yet
  d.file("fastrtps_aaaaaaaaaaaaaaaa_el", /*old=*/false);
  d.file("fast_datasharing_01.0f.00_0.0.1.3");  // a dead pool (no lock, mapped by no one)
  d.file("fastrtps_port7413");  // a living port: mapped by this process (no lock file, as in 2.9)
  d.file("sem.fastrtps_port7413_mutex");
  d.file("someone_else");

  // A user of the port: it maps it.
  const int pfd = ::open((d.path / "fastrtps_port7413").c_str(), O_RDWR);
  ASSERT_GE(pfd, 0);
  void* map = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, pfd, 0);
  ASSERT_NE(map, MAP_FAILED);
  // The living owner: a lock held on its own open file description.
  const int fd = ::open((d.path / "fastrtps_fedcba9876543210_el").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);

  // A dry run (afford doctor) names what the cleaning takes, and takes nothing.
  const auto dry = afford::shm::clean_stale(d.path.string(), std::chrono::milliseconds(60000), true,
                                            /*dry_run=*/true);
  for (const auto& f : dry.removed) EXPECT_TRUE(d.has(f)) << f << " was removed by a dry run";
  const auto r = afford::shm::clean_stale(d.path.string(), std::chrono::milliseconds(60000));
  ::close(fd);
  EXPECT_EQ(dry.removed.size(), r.removed.size());
  EXPECT_EQ(dry.removed_bytes, r.removed_bytes);

  std::vector<std::string> removed = r.removed;
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{
                         "fast_datasharing_01.0f.00_0.0.1.3", "fastrtps_0123456789abcdef",
                         "fastrtps_0123456789abcdef_el", "fastrtps_port7411",
                         "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex"}));
  EXPECT_EQ(r.segments_in_use, 3);  // the locked one, the mapped port and the young one
  for (const auto* kept : {"fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el",
                           "fastrtps_aaaaaaaaaaaaaaaa", "fastrtps_aaaaaaaaaaaaaaaa_el",
                           "fastrtps_port7413", "sem.fastrtps_port7413_mutex", "someone_else"})
    EXPECT_TRUE(d.has(kept)) << kept;
  ::munmap(map, 1);
  ::close(pfd);

  // Once the owner is gone (its lock released), a second pass takes it.
  const auto r2 = afford::shm::clean_stale(d.path.string(), std::chrono::milliseconds(60000));
  EXPECT_EQ(r2.removed.size(), 4u);  // the segment and its lock, the port and its semaphore
  EXPECT_FALSE(d.has("fastrtps_fedcba9876543210"));
}

TEST(ShmCleanup, MissingFolderIsNoError) {
  const auto r = afford::shm::clean_stale("/nonexistent/afford-shm");
  EXPECT_TRUE(r.removed.empty());
  EXPECT_EQ(r.segments_in_use, 0);
  EXPECT_FALSE(afford::shm::available_bytes("/nonexistent/afford-shm"));
}

}  // namespace
