#pragma once
// SIGINT/SIGTERM as events: construct before any thread exists (DDS's included). The signals are
// blocked in the calling thread, every later thread inherits the mask, and one thread reads them
// from a signalfd and calls on_signal, so no handler ever runs asynchronously.
#include <functional>
#include <thread>

namespace afford {

class StopSignals {
 public:
  explicit StopSignals(std::function<void(int signal)> on_signal);
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  int signal_fd_ = -1;
  int wake_fd_ = -1;
  std::thread thread_;
};

}  // namespace afford
