#pragma once
// A raw SocketCAN socket (PF_CAN, CAN_RAW) bound to one interface: RAII, non-blocking, kernel
// receive timestamps, receive filters, error frames as typed events, and sends that ride out a
// full transmit queue (ENOBUFS) for a bounded time.
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <afford/hal/can/frame.hpp>

namespace afford::hal::can {

/// Opening or configuring the socket failed; the message names the interface and the cause.
class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A receive filter: a frame passes when (frame id & mask) == (id & mask).
struct Filter {
  uint32_t id = 0;
  uint32_t mask = 0;
  bool extended = false;  ///< match extended frames (else standard ones only)
};

struct SocketOptions {
  /// Empty: every frame. Frames that match no filter never reach the process (and cannot be
  /// counted as foreign).
  std::vector<Filter> filters;
  bool error_frames = true;      ///< receive error frames (all classes) as ErrorEvents
  bool receive_own = false;      ///< see the frames this socket sent
  int receive_buffer_bytes = 0;  ///< SO_RCVBUF; 0: the kernel's default
  /// How long send() waits for room in a full transmit queue before giving up.
  std::chrono::microseconds send_timeout{1000};
};

/// Counters of one socket's life.
struct SocketStats {
  uint64_t sent = 0;
  uint64_t received = 0;
  uint64_t error_frames = 0;
  uint64_t send_retries = 0;   ///< ENOBUFS/EAGAIN answered by waiting and trying again
  uint64_t send_failures = 0;  ///< sends that returned anything but ok
  /// Frames the kernel dropped because this socket's receive queue was full (SO_RXQ_OVFL).
  uint64_t kernel_drops = 0;
};

class Socket final : public Bus {
 public:
  /// Opens and binds to `interface` (e.g. "can0", "vcan0"). Throws CanError when the kernel has
  /// no SocketCAN, the interface does not exist, or an option cannot be set.
  Socket(const std::string& interface, const SocketOptions& options = {});
  ~Socket() override;
  Socket(Socket&& o) noexcept;
  Socket& operator=(Socket&& o) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;

  /// True when this kernel can open CAN sockets at all (no throw).
  static bool kernel_supports_can();

  SendStatus send(const Frame& f) override;
  std::optional<Event> receive(std::chrono::nanoseconds timeout) override;
  /// Replaces the receive filters (empty: every frame).
  void set_filters(const std::vector<Filter>& filters);

  const std::string& interface() const { return interface_; }
  int fd() const { return fd_; }
  const SocketStats& stats() const { return stats_; }
  /// errno text of the last failed call, for logs.
  const std::string& last_error() const { return last_error_; }

 private:
  void close_fd();
  int fd_ = -1;
  std::string interface_;
  SocketOptions options_;
  SocketStats stats_;
  std::string last_error_;
  uint32_t last_drop_count_ = 0;
  std::deque<ErrorEvent> pending_;  ///< further events of the last error frame
};

}  // namespace afford::hal::can
