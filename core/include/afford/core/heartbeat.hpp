#pragma once
// The ComponentStatus heartbeat on afford/system/component_status (state QoS, keyed by name,
// MANUAL_BY_TOPIC liveliness with a kHeartbeatLeaseS lease): what `afford component list`, the
// scenario tools and ComponentMonitor see of a process. Every component has one (component.cpp);
// the scenario launcher has its own, so a dead launcher shows like a dead component.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include <afford/core/node.hpp>
#include <afford/msg/system_traits.hpp>

namespace afford {

inline constexpr const char* kComponentStatusTopic = "afford/system/component_status";
/// Liveliness lease of the heartbeat: a component that has not published for this long is dead.
inline constexpr double kHeartbeatLeaseS = 1.0;
/// Heartbeat period (also publishes on every state change).
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{250};  // 4 per lease: jitter-proof

/// This machine's host name (gethostname).
std::string host_name();

class Heartbeat {
 public:
  /// Starts in state CONFIGURING (not yet published). last_error: the text each heartbeat carries.
  Heartbeat(Node& node, const std::string& name, const std::string& kind,
            std::function<std::string()> last_error = {});
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

  /// Publishes the new state at once.
  void set_state(msg::ComponentState s);
  /// Publishes every kHeartbeatPeriod from now on (a thread of its own).
  void start_thread();
  /// The last word: the final state, delivered, then the instance disposed, so that monitors tell a
  /// clean stop from a crash.
  void finish(msg::ComponentState final_state);

 private:
  void stop_thread();
  void publish_locked();

  std::function<std::string()> last_error_;
  std::chrono::steady_clock::time_point start_;
  Publisher<msg::ComponentStatus> pub_;
  msg::ComponentStatus status_;
  uint64_t seq_ = 0;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace afford
