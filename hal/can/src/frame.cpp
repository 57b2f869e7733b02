#include <afford/hal/can/frame.hpp>

#include <linux/can.h>
#include <linux/can/error.h>

#include <stdexcept>

#include <fmt/format.h>

namespace afford::hal::can {

void check(const Frame& f) {
  if (f.dlc > kMaxDlc) throw std::invalid_argument(fmt::format("CAN frame DLC {} > 8", f.dlc));
  const uint32_t max_id = f.extended ? kMaxExtendedId : kMaxStandardId;
  if (f.id > max_id)
    throw std::invalid_argument(
        fmt::format("CAN identifier 0x{:X} does not fit {} bits", f.id, f.extended ? 29 : 11));
}

std::string to_string(const Frame& f) {
  std::string s = f.extended ? fmt::format("{:08X}#", f.id) : fmt::format("{:03X}#", f.id);
  if (f.rtr) return s + "R";
  for (int i = 0; i < f.dlc && i < kMaxDlc; ++i) s += fmt::format("{:02X}", f.data[i]);
  return s;
}

const char* to_string(ErrorKind k) {
  switch (k) {
    case ErrorKind::tx_timeout:
      return "tx_timeout";
    case ErrorKind::lost_arbitration:
      return "lost_arbitration";
    case ErrorKind::controller_warning:
      return "error_warning";
    case ErrorKind::controller_passive:
      return "error_passive";
    case ErrorKind::controller_active:
      return "error_active";
    case ErrorKind::rx_overflow:
      return "rx_overflow";
    case ErrorKind::tx_overflow:
      return "tx_overflow";
    case ErrorKind::protocol_violation:
      return "protocol_violation";
    case ErrorKind::transceiver:
      return "transceiver";
    case ErrorKind::no_ack:
      return "no_ack";
    case ErrorKind::bus_off:
      return "bus_off";
    case ErrorKind::bus_error:
      return "bus_error";
    case ErrorKind::restarted:
      return "restarted";
    case ErrorKind::interface_down:
      return "interface_down";
  }
  return "?";
}

const char* to_string(BusState s) {
  switch (s) {
    case BusState::unknown:
      return "unknown";
    case BusState::active:
      return "active";
    case BusState::warning:
      return "warning";
    case BusState::passive:
      return "passive";
    case BusState::bus_off:
      return "bus_off";
    case BusState::down:
      return "down";
  }
  return "?";
}

const char* to_string(SendStatus s) {
  switch (s) {
    case SendStatus::ok:
      return "ok";
    case SendStatus::queue_full:
      return "queue_full";
    case SendStatus::bus_down:
      return "bus_down";
    case SendStatus::error:
      return "error";
  }
  return "?";
}

std::vector<ErrorEvent> decode_error_frame(uint32_t cls, const std::array<uint8_t, 8>& d,
                                           int64_t stamp_ns) {
  std::vector<ErrorEvent> out;
  // Error counters are in bytes 6 and 7 where CAN_ERR_CNT is set (kernel >= 5.x drivers).
  const uint8_t tx = (cls & CAN_ERR_CNT) ? d[6] : 0;
  const uint8_t rx = (cls & CAN_ERR_CNT) ? d[7] : 0;
  auto add = [&](ErrorKind k) { out.push_back({k, stamp_ns, tx, rx}); };
  if (cls & CAN_ERR_TX_TIMEOUT) add(ErrorKind::tx_timeout);
  if (cls & CAN_ERR_LOSTARB) add(ErrorKind::lost_arbitration);
  if (cls & CAN_ERR_CRTL) {
    const uint8_t c = d[1];
    if (c & CAN_ERR_CRTL_RX_OVERFLOW) add(ErrorKind::rx_overflow);
    if (c & CAN_ERR_CRTL_TX_OVERFLOW) add(ErrorKind::tx_overflow);
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) add(ErrorKind::controller_warning);
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) add(ErrorKind::controller_passive);
    if (c & CAN_ERR_CRTL_ACTIVE) add(ErrorKind::controller_active);
  }
  if (cls & CAN_ERR_PROT) add(ErrorKind::protocol_violation);
  if (cls & CAN_ERR_TRX) add(ErrorKind::transceiver);
  if (cls & CAN_ERR_ACK) add(ErrorKind::no_ack);
  if (cls & CAN_ERR_BUSOFF) add(ErrorKind::bus_off);
  if (cls & CAN_ERR_BUSERROR) add(ErrorKind::bus_error);
  if (cls & CAN_ERR_RESTARTED) add(ErrorKind::restarted);
  return out;
}

BusState next_state(BusState s, ErrorKind e) {
  switch (e) {
    case ErrorKind::controller_warning:
      return s == BusState::passive ? s : BusState::warning;
    case ErrorKind::controller_passive:
      return BusState::passive;
    case ErrorKind::controller_active:
    case ErrorKind::restarted:
      return BusState::active;
    case ErrorKind::bus_off:
      return BusState::bus_off;
    case ErrorKind::interface_down:
      return BusState::down;
    default:
      return s;
  }
}

}  // namespace afford::hal::can
