#include <afford/robot/state_buffer.hpp>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace afford::robot {
namespace {

double ms(int64_t ns) {
  return static_cast<double>(ns) * 1e-6;
}

TimedState interpolate(const TimedState& a, const TimedState& b, int64_t t_ns) {
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  TimedState out;
  out.t_ns = t_ns;
  out.q = a.q + s * (b.q - a.q);
  const Eigen::Quaterniond ra(a.X_WS.linear()), rb(b.X_WS.linear());
  out.X_WS.linear() = ra.slerp(s, rb).toRotationMatrix();
  out.X_WS.translation() = a.X_WS.translation() + s * (b.X_WS.translation() - a.X_WS.translation());
  return out;
}

}  // namespace

void StateBuffer::add(TimedState s) {
  if (!s.X_WS.matrix().allFinite() || !s.q.allFinite())
    throw std::invalid_argument(
        fmt::format("a robot state at {} ns has a non-finite pose or joint value", s.t_ns));
  if (!states_.empty() && s.q.size() != states_.front().q.size())
    throw std::invalid_argument(fmt::format("a robot state of {} joints, the buffer holds {}",
                                            s.q.size(), states_.front().q.size()));
  const auto it = std::lower_bound(states_.begin(), states_.end(), s.t_ns,
                                   [](const TimedState& x, int64_t t) { return x.t_ns < t; });
  if (it != states_.end() && it->t_ns == s.t_ns)
    *it = std::move(s);
  else
    states_.insert(it, std::move(s));
  while (states_.size() > 1 && states_.back().t_ns - states_.front().t_ns > options_.horizon_ns)
    states_.pop_front();
}

std::optional<TimedState> StateBuffer::at(int64_t t_ns, std::string* why) const {
  const auto refuse = [&](std::string reason) -> std::optional<TimedState> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  if (states_.empty()) return refuse("no robot state yet");
  const int64_t tol = options_.max_extrapolation_ns;
  if (t_ns < states_.front().t_ns - tol)
    return refuse(fmt::format("{:.1f} ms older than the oldest robot state kept",
                              ms(states_.front().t_ns - t_ns)));
  if (t_ns > states_.back().t_ns + tol)
    return refuse(
        fmt::format("{:.1f} ms newer than the newest robot state", ms(t_ns - states_.back().t_ns)));
  if (t_ns <= states_.front().t_ns) return states_.front();
  if (t_ns >= states_.back().t_ns) return states_.back();
  const auto b = std::lower_bound(states_.begin(), states_.end(), t_ns,
                                  [](const TimedState& x, int64_t t) { return x.t_ns < t; });
  if (b->t_ns == t_ns) return *b;
  const auto a = std::prev(b);
  if (b->t_ns - a->t_ns > options_.max_gap_ns)
    return refuse(fmt::format("between two robot states {:.1f} ms apart (more than {:.1f} ms)",
                              ms(b->t_ns - a->t_ns), ms(options_.max_gap_ns)));
  return interpolate(*a, *b, t_ns);
}

}  // namespace afford::robot
