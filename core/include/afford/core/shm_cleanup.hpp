#pragma once
// Removal of the shared-memory files that Fast DDS leaves in /dev/shm when a process dies without
// deleting its participant (SIGKILL, a crash). Each Fast DDS segment and port has an "_el" lock
// file that its owner holds locked (flock) while it lives; a lock nobody holds marks a dead owner.
// This is what `fastdds shm clean` (fastdds-tools) does, here without Python so that the launcher
// and the tests can run it after every crash. fast_datasharing_* files carry no owner lock and are
// left alone.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace afford::shm {

struct CleanReport {
  std::vector<std::string> removed;  // file names (without the directory); dry run: would be
  uint64_t removed_bytes = 0;        // their sizes
  int segments_in_use = 0;           // locks held by a living process
};

/// Files younger than this are taken to be in use: a starting process creates a file a moment
/// before it maps or locks it.
inline constexpr std::chrono::milliseconds kYoungFileAge{2000};

/// Removes the segments, ports, semaphores and data-sharing pools no living process uses from
/// `dir`. Files younger than `min_age` are left: a starting process creates a file a moment
/// before it maps or locks it (and a file in use is written, which keeps its time recent).
/// Processes whose /proc/PID/maps cannot be read are taken not to use these files.
/// own_maps: whether this process's own mappings count as use. Fast DDS keeps the segments of the
/// peers it talked to mapped until the process ends, also after its participants are deleted: a
/// process that has deleted all of its participants (the scenario launcher at its end) passes
/// false. dry_run: reports what it would remove and removes nothing (`afford doctor`).
CleanReport clean_stale(const std::string& dir = "/dev/shm",
                        std::chrono::milliseconds min_age = kYoungFileAge, bool own_maps = true,
                        bool dry_run = false);

/// Bytes a new file in `dir` can still take (statvfs); nullopt where `dir` cannot be examined.
std::optional<uint64_t> available_bytes(const std::string& dir = "/dev/shm");

}  // namespace afford::shm
