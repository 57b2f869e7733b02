#pragma once
// Helpers for afford's tests: a DDS domain id of one's own, child processes that are always
// cleaned up, and the paths of the built executables.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace afford::testing {

/// Expects f() to throw an E whose message contains every one of `parts`.
template <class E, class F>
void expect_throw_with(F f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

/// Writes text to a new file under /tmp and returns its path.
std::string write_temp_file(const std::string& text, const std::string& suffix = "");

/// Takes a DDS domain id (100..232) no other running test holds (a lock file per id) and exports
/// it as AFFORD_DOMAIN for this process and its children. Held until the process ends.
int claim_domain();

/// A file of the real third-party test data (tests/data/manifest.tsv): $AFFORD_TEST_DATA/file, or
/// nullopt when the variable is unset or the file is not there. Then it prints the one line that
/// says so and how to get the data (scripts/test.sh counts these lines); the caller skips:
///   const auto cloud = test_data("pointclouds/office1.pcd");
///   if (!cloud) GTEST_SKIP() << "no test data";
std::optional<std::string> test_data(const std::string& file);

/// How many times slower than a plain build this build runs: $AFFORD_TEST_TIME_SCALE (CTest sets
/// it to AFFORD_TEST_TIME_SCALE, 4 under AFFORD_SANITIZE), else 1. The bounded waits below
/// (Child::wait, run, eventually) stretch by it, as do time budgets the tests give the code.
double time_scale();
std::chrono::milliseconds scaled(std::chrono::milliseconds timeout);

/// Path of an executable of the build (bin/ next to the test binaries).
std::string bin(const std::string& name);

/// A child process. Its stdout and stderr go to files read by output(); the destructor stops it
/// if it still runs (SIGTERM, SIGKILL after 3 s), so a failing test never leaves a process behind,
/// and removes the shared-memory files of a child that died by a signal.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env = {});
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  /// Waits for exit; returns the exit code, 128+signal if killed, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout);
  /// SIGTERM, then SIGKILL after the grace period; returns as wait().
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  std::string stdout_text() const;
  std::string stderr_text() const;

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool exited_ = false;
  std::string out_path_, err_path_;
};

/// Runs argv to completion (bounded), returning exit code and output.
struct RunResult {
  int exit_code;
  std::string out;
  std::string err;
};
RunResult run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
              const std::map<std::string, std::string>& env = {});

/// A fresh folder under the temporary directory, removed with what it holds when this goes.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "afford_test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// A file name in it.
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// Polls pred every 10 ms until it holds or the timeout passes (for conditions with no event).
bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

}  // namespace afford::testing
