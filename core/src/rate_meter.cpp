#include <afford/core/rate_meter.hpp>

#include <algorithm>
#include <cmath>

namespace afford {

void RateMeter::add(int64_t t_ns) {
  t_ns_.push_back(t_ns);
  while (t_ns_.size() > window_ + 1) t_ns_.pop_front();
}

RateMeter::Stats RateMeter::stats() const {
  Stats s;
  s.samples = t_ns_.size();
  if (t_ns_.size() < 2) return s;
  double sum = 0, sum2 = 0, mn = 1e300, mx = 0;
  for (std::size_t i = 1; i < t_ns_.size(); ++i) {
    const double d = static_cast<double>(t_ns_[i] - t_ns_[i - 1]) * 1e-9;
    sum += d;
    sum2 += d * d;
    mn = std::min(mn, d);
    mx = std::max(mx, d);
  }
  const double n = static_cast<double>(t_ns_.size() - 1);
  const double mean = sum / n;
  s.rate_hz = mean > 0 ? 1.0 / mean : 0;
  s.min_period_s = mn;
  s.max_period_s = mx;
  s.stddev_period_s = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  return s;
}

}  // namespace afford
