#pragma once
// Arrival-rate statistics over a sliding window (`afford topic hz`, the example listener).
#include <cstddef>
#include <cstdint>
#include <deque>

namespace afford {

class RateMeter {
 public:
  explicit RateMeter(std::size_t window = 1000) : window_(window) {}
  /// Records an arrival at t_ns (monotonic clock).
  void add(int64_t t_ns);
  struct Stats {
    double rate_hz = 0;  ///< mean rate over the window
    double min_period_s = 0;
    double max_period_s = 0;
    double stddev_period_s = 0;
    std::size_t samples = 0;  ///< arrivals in the window
  };
  Stats stats() const;

 private:
  std::size_t window_;
  std::deque<int64_t> t_ns_;
};

}  // namespace afford
