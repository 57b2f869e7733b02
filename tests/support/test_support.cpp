#include "test_support.hpp"

#include <afford/core/shm_cleanup.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace afford::testing {

int claim_domain() {
  static int claimed = -1;
  if (claimed >= 0) return claimed;
  for (int d = 100; d <= 232; ++d) {
    const std::string path = "/tmp/afford-test-domain-" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      claimed = d;  // fd stays open (and locked) until the process exits
      ::setenv("AFFORD_DOMAIN", std::to_string(d).c_str(), 1);
      return d;
    }
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain id in 100..232 for this test");
}

std::optional<std::string> test_data(const std::string& file) {
  const char* root = std::getenv("AFFORD_TEST_DATA");
  const std::string path = root ? std::string(root) + "/" + file : std::string();
  if (root && *root && std::filesystem::is_regular_file(path)) return path;
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string who =
      test ? std::string(test->test_suite_name()) + "." + test->name() : std::string("this test");
  std::cout << "SKIPPED (no test data): " << who << " needs " << file << ": "
            << (root && *root ? path + " is missing" : std::string("AFFORD_TEST_DATA is not set"))
            << "; get it with: bash scripts/fetch-test-data.sh" << std::endl;
  return std::nullopt;
}

std::string bin(const std::string& name) {
#ifdef AFFORD_BIN_DIR
  return std::string(AFFORD_BIN_DIR) + "/" + name;
#else
  return name;
#endif
}

namespace {
// A new, empty file /tmp/afford-test-XXXXXX.<what>; the caller removes it.
std::string temp_path(const std::string& what) {
  std::string tmpl = "/tmp/afford-test-XXXXXX." + what;
  const int fd = ::mkstemps(tmpl.data(), static_cast<int>(what.size()) + 1);
  if (fd < 0) throw std::runtime_error("mkstemps failed");
  ::close(fd);
  return tmpl;
}
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

std::string write_temp_file(const std::string& text, const std::string& suffix) {
  const std::string path = temp_path("in" + suffix);
  std::ofstream(path) << text;
  return path;
}

Child::Child(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env)
    : out_path_(temp_path("out")), err_path_(temp_path("err")) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_path_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_path_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // Children start with default signal handling and no blocked signals (the test may block some).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    const std::string s(*e);
    const auto key = s.substr(0, s.find('='));
    if (!env.count(key)) envs.push_back(s);
  }
  for (const auto& [k, v] : env) envs.push_back(k + "=" + v);
  std::vector<char*> cargv, cenv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  for (const auto& e : envs) cenv.push_back(const_cast<char*>(e.c_str()));
  cenv.push_back(nullptr);
  const int rc = ::posix_spawnp(&pid_, cargv[0], &fa, &attr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
}

Child::~Child() {
  // SIGTERM first: a component that ends normally deletes its DDS entities; SIGKILL would leave
  // its shared-memory segments in /dev/shm (64 MiB each, they add up over a test suite).
  if (running()) stop(std::chrono::milliseconds(3000));
  // What a child killed by a signal (by the test or by the grace running out) left behind.
  if (exited_ && WIFSIGNALED(status_)) afford::shm::clean_stale();
  ::unlink(out_path_.c_str());
  ::unlink(err_path_.c_str());
}

bool Child::running() {
  if (exited_) return false;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    exited_ = true;
    status_ = st;
    return false;
  }
  return r == 0;
}

void Child::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

double time_scale() {
  static const double scale = [] {
    const char* v = std::getenv("AFFORD_TEST_TIME_SCALE");
    const double s = v ? std::atof(v) : 1.0;
    return s >= 1.0 ? s : 1.0;  // unset, malformed or < 1: no stretching, never shrinking
  }();
  return scale;
}

std::chrono::milliseconds scaled(std::chrono::milliseconds timeout) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(timeout.count() * time_scale()));
}

int Child::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + scaled(timeout);
  while (running()) {
    if (std::chrono::steady_clock::now() > deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // waitpid has no timeout
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

int Child::stop(std::chrono::milliseconds grace) {
  signal(SIGTERM);
  const int rc = wait(grace);
  if (rc != -1) return rc;
  signal(SIGKILL);
  return wait(std::chrono::milliseconds(5000));
}

std::string Child::stdout_text() const {
  return slurp(out_path_);
}
std::string Child::stderr_text() const {
  return slurp(err_path_);
}

RunResult run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
              const std::map<std::string, std::string>& env) {
  Child c(argv, env);
  int rc = c.wait(timeout);
  if (rc == -1) rc = c.stop(std::chrono::milliseconds(1000));
  return {rc, c.stdout_text(), c.stderr_text()};
}

TempDir::TempDir(const std::string& prefix) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + ".XXXXXX")).string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + tmpl);
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + scaled(timeout);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace afford::testing
