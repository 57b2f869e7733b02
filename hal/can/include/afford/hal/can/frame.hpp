#pragma once
// CAN frames and bus events as plain data: the protocol code and its tests need no socket.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace afford::hal::can {

/// Largest identifier of a standard (11-bit) frame.
inline constexpr uint32_t kMaxStandardId = 0x7FF;
/// Largest identifier of an extended (29-bit) frame.
inline constexpr uint32_t kMaxExtendedId = 0x1FFFFFFF;
/// Payload bytes of a classic CAN frame.
inline constexpr uint8_t kMaxDlc = 8;

struct Frame {
  uint32_t id = 0;        ///< 11-bit, or 29-bit when extended
  bool extended = false;  ///< 29-bit identifier
  bool rtr = false;       ///< remote transmission request (no payload)
  uint8_t dlc = 0;        ///< payload length, 0..8
  std::array<uint8_t, kMaxDlc> data{};
  /// Kernel receive time (CLOCK_REALTIME, ns since the epoch); 0 when unknown or not received.
  int64_t stamp_ns = 0;

  bool operator==(const Frame& o) const {
    return id == o.id && extended == o.extended && rtr == o.rtr && dlc == o.dlc && data == o.data;
  }
};

/// Throws std::invalid_argument for an identifier or length a classic CAN frame cannot have.
void check(const Frame& f);

/// candump's notation: "123#DEADBEEF", "1ABCDEF0#00", "123#R".
std::string to_string(const Frame& f);

/// What the controller reports in error frames (linux/can/error.h), one kind per event.
enum class ErrorKind {
  tx_timeout,          ///< a frame could not be sent in time
  lost_arbitration,    ///< (normal on a busy bus; counted, not an error of ours)
  controller_warning,  ///< error counters reached the warning level (96)
  controller_passive,  ///< error counters reached error passive (128)
  controller_active,   ///< back to error active
  rx_overflow,         ///< the controller's receive buffer overflowed: frames were lost
  tx_overflow,
  protocol_violation,  ///< bit, form, stuff errors...
  transceiver,         ///< wiring: CAN_H / CAN_L shorted or open
  no_ack,              ///< nobody acknowledged a frame: no other node on the bus
  bus_off,             ///< the controller left the bus (error counter > 255)
  bus_error,           ///< generic bus error
  restarted,           ///< the controller restarted after bus-off
  interface_down,      ///< the interface went down or away (not an error frame: a socket error)
};
const char* to_string(ErrorKind k);

struct ErrorEvent {
  ErrorKind kind;
  int64_t stamp_ns = 0;
  uint8_t tx_errors = 0;  ///< transmit error counter, where the controller reports it
  uint8_t rx_errors = 0;  ///< receive error counter
};

/// Decodes the raw form of an error frame: `id` with the error class bits (CAN_ERR_*, without
/// CAN_ERR_FLAG) and its 8 data bytes. One frame can report several events.
std::vector<ErrorEvent> decode_error_frame(uint32_t error_class, const std::array<uint8_t, 8>& data,
                                           int64_t stamp_ns);

/// The error state a controller is in after a sequence of events.
enum class BusState { unknown, active, warning, passive, bus_off, down };
const char* to_string(BusState s);
/// The state after `e` (events that say nothing about the state leave it unchanged).
BusState next_state(BusState s, ErrorKind e);

/// What a receive call returns: a data frame or an error event.
using Event = std::variant<Frame, ErrorEvent>;

/// Result of a send.
enum class SendStatus {
  ok,
  queue_full,  ///< ENOBUFS / EAGAIN persisted until the send timeout: the bus is congested or off
  bus_down,    ///< the interface is down or gone (ENETDOWN, ENODEV, ENXIO)
  error,       ///< any other failure (the socket's last_error says which)
};
const char* to_string(SendStatus s);

/// A CAN bus as the protocol code sees it: the SocketCAN socket in production, an in-memory
/// pair in the protocol tests.
class Bus {
 public:
  virtual ~Bus() = default;
  virtual SendStatus send(const Frame& f) = 0;
  /// Waits up to `timeout` for the next event; nullopt when none came (0: do not wait).
  virtual std::optional<Event> receive(std::chrono::nanoseconds timeout) = 0;
};

}  // namespace afford::hal::can
