#pragma once
// A child process the CLI waits for (the snapshot's browser, a scenario's start and stop): it
// shares our output, runs with the signal mask cleared (ours blocks SIGINT/SIGTERM for the signal
// thread), and is ended (SIGTERM, SIGKILL after a grace) when it outlives its time, when the user
// presses Ctrl-C, or when the Child is destroyed.
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

namespace afford::cli {

class Child {
 public:
  /// Starts argv[0] (a path, or a name looked up on PATH). Throws std::runtime_error naming it.
  explicit Child(const std::vector<std::string>& argv);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  /// Its exit status (128 + N for signal N) once it exits; -1 when `timeout` passed or `stop` was
  /// set first (it has been ended then).
  int wait(std::chrono::duration<double> timeout, const std::atomic<bool>& stop);

 private:
  void end();
  pid_t pid_ = -1;
};

}  // namespace afford::cli
