#include <afford/core/data_dir.hpp>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace afford {
namespace {

namespace fs = std::filesystem;

// <prefix>/share/afford beside <prefix>/bin/NAME, or "" for an executable of a build tree.
std::string installed_data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = exe.parent_path().parent_path() / AFFORD_INSTALL_DATA_SUBDIR;
  return fs::is_directory(dir / "components", ec) ? dir.string() : std::string();
}

}  // namespace

std::string data_dir() {
  if (const char* d = std::getenv("AFFORD_DATA_DIR"); d && *d) return d;
  static const std::string found = [] {
    const std::string installed = installed_data_dir();
    return installed.empty() ? std::string(AFFORD_SOURCE_DIR) : installed;
  }();
  return found;
}

std::string data_file(std::string_view relative) {
  return data_dir() + "/" + std::string(relative);
}

}  // namespace afford
