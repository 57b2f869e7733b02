#include <afford/core/files.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include <fmt/format.h>

namespace afford::files {
namespace {

namespace fs = std::filesystem;

std::string errno_text() {
  return std::strerror(errno);
}

// A file descriptor closed on scope exit (RAII for the temporary file).
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Closes now; false (errno set) where close reports a deferred write error.
  bool close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }

 private:
  int fd_;
};

// What kind of thing is at `path` (lstat: a symlink is itself), for the error message.
const char* kind_of(mode_t m) {
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISDIR(m)) return "a directory";
  return "not a regular file";
}

// Refuses a target that exists and is not a regular file (nothing is written then).
void check_target(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw FileError(fmt::format("cannot write '{}': {}", path, errno_text()));
  }
  if (!S_ISREG(st.st_mode))
    throw FileError(fmt::format("refusing to write '{}': it is {}, not a regular file", path,
                                kind_of(st.st_mode)));
}

// An empty temporary file beside `path` (mkstemp: O_EXCL, mode 0600), its path in *tmp.
Fd make_temporary(const std::string& path, std::string* tmp) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw FileError(fmt::format("cannot write '{}': no temporary file in '{}': {}", path,
                                dir.string(), errno_text()));
  *tmp = name.data();
  return Fd(fd);
}

// fsync, close and rename the filled temporary file over path; throws naming path.
void commit(Fd& fd, const std::string& tmp, const std::string& path) {
  if (::fsync(fd.get()) != 0)
    throw FileError(fmt::format("cannot write '{}': fsync failed: {}", path, errno_text()));
  if (!fd.close())
    throw FileError(fmt::format("cannot write '{}': close failed: {}", path, errno_text()));
  // The regular file the new content replaces keeps its permissions (mkstemp made 0600).
  struct stat st {};
  const mode_t mode = ::stat(path.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0644;
  ::chmod(tmp.c_str(), mode);
  check_target(path);  // still not a device, FIFO or link
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw FileError(fmt::format("cannot write '{}': rename failed: {}", path, errno_text()));
}

}  // namespace

uintmax_t check_input(const std::string& path, uintmax_t max_bytes, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw FileError(fmt::format("cannot read {} '{}': {}", what, path, errno_text()));
  if (!S_ISREG(st.st_mode))
    throw FileError(fmt::format("cannot read {} '{}': it is {}, not a regular file", what, path,
                                kind_of(st.st_mode)));
  const auto size = static_cast<uintmax_t>(st.st_size);
  if (size > max_bytes)
    throw FileError(fmt::format("{} '{}' is {} bytes, more than the {} a {} may have", what, path,
                                size, max_bytes, what));
  return size;
}

std::string read_input(const std::string& path, uintmax_t max_bytes, const std::string& what) {
  check_input(path, max_bytes, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(fmt::format("cannot read {} '{}'", what, path));
  std::string out;
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    out.append(chunk.data(), static_cast<size_t>(in.gcount()));
    if (out.size() > max_bytes)
      throw FileError(
          fmt::format("{} '{}' grew past {} bytes while it was read", what, path, max_bytes));
  }
  if (in.bad()) throw FileError(fmt::format("cannot read {} '{}': read error", what, path));
  return out;
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  check_target(path);
  std::string tmp;
  Fd fd = make_temporary(path, &tmp);
  try {
    write(tmp);
    commit(fd, tmp, path);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
}

void write_atomically(const std::string& path, std::string_view content) {
  check_target(path);
  std::string tmp;
  Fd fd = make_temporary(path, &tmp);
  try {
    for (size_t done = 0; done < content.size();) {
      const ssize_t n = ::write(fd.get(), content.data() + done, content.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw FileError(fmt::format("cannot write '{}': {}", path, errno_text()));
      done += static_cast<size_t>(n);
    }
    commit(fd, tmp, path);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
}

std::optional<uint64_t> parse_count(std::string_view text) {
  if (text.empty()) return std::nullopt;
  uint64_t x = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto d = static_cast<uint64_t>(c - '0');
    if (x > (std::numeric_limits<uint64_t>::max() - d) / 10) return std::nullopt;
    x = x * 10 + d;
  }
  return x;
}

}  // namespace afford::files
