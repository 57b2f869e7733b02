#pragma once
// Live view of the components on a DDS domain, from their ComponentStatus heartbeats. A component
// is reported dead when its heartbeat writer loses liveliness (process killed or hung: within
// kHeartbeatLeaseS) and stopped when it disposed its status (clean exit).
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <afford/core/node.hpp>
#include <afford/msg/system_traits.hpp>

namespace afford {

class ComponentMonitor {
 public:
  enum class Liveness { alive, stopped, dead };
  struct Entry {
    msg::ComponentStatus status;  ///< the last heartbeat received
    Liveness liveness = Liveness::alive;
    std::chrono::steady_clock::time_point last_change;
  };
  using Callback = std::function<void(const Entry&)>;

  /// on_change runs on a DDS thread whenever an entry changes liveness or state.
  explicit ComponentMonitor(Node& node, Callback on_change = {});
  ~ComponentMonitor();

  std::vector<Entry> snapshot() const;
  /// Waits until pred(snapshot) holds; false on timeout.
  bool wait_until(const std::function<bool(const std::vector<Entry>&)>& pred,
                  std::chrono::milliseconds timeout) const;

 private:
  struct State;
  std::shared_ptr<State> state_;
  Subscription sub_;
};

const char* to_string(ComponentMonitor::Liveness l);
const char* to_string(msg::ComponentState s);

}  // namespace afford
