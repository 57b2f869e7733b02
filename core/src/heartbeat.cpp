#include <afford/core/heartbeat.hpp>

#include <unistd.h>

#include <afford/core/node.hpp>
#include <afford/msg/time.hpp>

#ifndef AFFORD_VERSION
#define AFFORD_VERSION "unknown"
#endif

namespace afford {

std::string host_name() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

Heartbeat::Heartbeat(Node& node, const std::string& name, const std::string& kind,
                     std::function<std::string()> last_error)
    : last_error_(std::move(last_error)), start_(std::chrono::steady_clock::now()) {
  Qos q = Qos::state();
  q.liveliness_lease_s = kHeartbeatLeaseS;
  pub_ = node.publish<msg::ComponentStatus>(kComponentStatusTopic, q);
  status_.name(name);
  status_.kind(kind);
  status_.host(host_name());
  status_.pid(static_cast<int32_t>(::getpid()));
  status_.version(AFFORD_VERSION);
  msg::set_time(status_.started());
}

Heartbeat::~Heartbeat() {
  stop_thread();
}

void Heartbeat::set_state(msg::ComponentState s) {
  std::lock_guard lock(mutex_);
  status_.state(s);
  publish_locked();
}

void Heartbeat::start_thread() {
  thread_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!cv_.wait_for(lock, kHeartbeatPeriod, [&] { return stopping_.load(); }))
      publish_locked();
  });
}

void Heartbeat::stop_thread() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Heartbeat::finish(msg::ComponentState final_state) {
  stop_thread();
  std::lock_guard lock(mutex_);
  status_.state(final_state);
  publish_locked();
  pub_.flush(std::chrono::milliseconds(500));
  pub_.dispose(status_);
  pub_.flush(std::chrono::milliseconds(500));
}

void Heartbeat::publish_locked() {
  status_.uptime_s(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  status_.heartbeat_seq(seq_++);
  status_.last_error(last_error_ ? last_error_() : std::string());
  pub_.publish(status_);
}

}  // namespace afford
