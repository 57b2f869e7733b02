#pragma once
// Files read and written safely (issue 25): inputs must be regular files of a bounded size (a
// device such as /dev/zero, a FIFO or a directory given as a scene, URDF, chart or map would be
// read without end), and outputs are written through a temporary file beside the target, made with
// O_EXCL, checked at every write, fsync'ed and renamed over the target, which must be a regular
// file or absent: a device node (/dev/full, /dev/null), a FIFO, a symlink or a directory is never
// replaced. No DDS here.
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace afford::files {

/// Why a file could not be read or written; the message names the file.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Size limits of the inputs (bytes). Hand-written text files (scenes, descriptions, scenarios,
/// parameters, rules, charts) are kB; URDFs kB to a few MB (meshes are separate files).
constexpr uintmax_t kMaxTextBytes = 16u << 20;
constexpr uintmax_t kMaxUrdfBytes = 32u << 20;

/// The size of the input `path`, which must be a regular file (symlinks to one are followed) of at
/// most max_bytes. `what` names it in the errors ("URDF", "map file").
uintmax_t check_input(const std::string& path, uintmax_t max_bytes, const std::string& what);

/// The whole content of a checked input (check_input, then read; a file that grows while it is
/// read is cut at max_bytes and refused).
std::string read_input(const std::string& path, uintmax_t max_bytes, const std::string& what);

/// Writes `path` through a temporary file in its folder: `write` gets the temporary file's path and
/// fills it (any library that writes to a path), then it is fsync'ed and renamed over `path`. An
/// existing `path` that is not a regular file is refused before anything is written; every
/// failure (open, write, fsync, rename) throws FileError naming `path`, and the temporary file is
/// removed. Readers never see half a file.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

/// The same for content in memory.
void write_atomically(const std::string& path, std::string_view content);

/// An unsigned decimal count: digits only (no sign, no blanks, no "0x"), at most UINT64_MAX. A
/// header field or option of "-1" is refused, where std::stoull would wrap it to 2^64 - 1.
std::optional<uint64_t> parse_count(std::string_view text);

}  // namespace afford::files
