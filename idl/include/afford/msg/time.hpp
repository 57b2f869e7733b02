#pragma once
// Time stamps of the IDL types: nanoseconds since the epoch (CLOCK_REALTIME, the clock of kernel
// receive timestamps and of afford::now_stamp) to and from common.idl's Time and Header.
#include <chrono>
#include <cstdint>

#include <afford/msg/common.h>

namespace afford::msg {

inline int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

inline int64_t to_ns(const Time& t) {
  return static_cast<int64_t>(t.sec()) * 1'000'000'000 + t.nanosec();
}

/// Sets a Time to `ns` since the epoch (default: now).
inline void set_time(Time& t, int64_t ns = realtime_ns()) {
  t.sec(static_cast<int32_t>(ns / 1'000'000'000));
  t.nanosec(static_cast<uint32_t>(ns % 1'000'000'000));
}

/// Sets the header's stamp (ns since the epoch; default: now) and sequence number.
inline void stamp(Header& h, uint64_t seq, int64_t ns = realtime_ns()) {
  set_time(h.stamp(), ns);
  h.seq(seq);
}

/// The same source frame: the messages made from one cloud (its Primitives, the
/// AffordanceHypotheses made from those) share its header.
inline bool same_frame(const Header& a, const Header& b) {
  return a.stamp().sec() == b.stamp().sec() && a.stamp().nanosec() == b.stamp().nanosec() &&
         a.frame_id() == b.frame_id() && a.seq() == b.seq();
}

}  // namespace afford::msg
