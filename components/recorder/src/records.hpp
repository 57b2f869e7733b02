#pragma once
// MCAP's wire pieces (https://mcap.dev/spec): opcodes, little-endian fields, length-prefixed
// strings, bytes and maps; a bounds-checked reader that names the offset of what it cannot read.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <afford/mcap/mcap.hpp>

namespace afford::mcap::detail {

inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// A record's opcode and content length precede its content: 1 + 8 bytes.
inline constexpr size_t kRecordPrefix = 9;

/// MCAP's CRC-32 (zlib's) of bytes, continuing from crc.
inline uint32_t crc32_of(uint32_t crc, std::string_view bytes) {
  return static_cast<uint32_t>(
      ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

/// An open file descriptor, closed on destruction.
struct Fd {
  int fd = -1;
  Fd() = default;
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

/// Counts a message into statistics (the writer's, or a reader's scan).
inline void count(Statistics& st, const Message& m) {
  if (st.message_count == 0) st.message_start_time_ns = st.message_end_time_ns = m.log_time_ns;
  st.message_start_time_ns = std::min(st.message_start_time_ns, m.log_time_ns);
  st.message_end_time_ns = std::max(st.message_end_time_ns, m.log_time_ns);
  ++st.message_count;
  ++st.channel_message_counts[m.channel_id];
}

/// Appends MCAP fields to a byte string.
struct Out {
  std::string& s;
  template <class T>
  void le(T v) {  // the host is little-endian (x86-64, aarch64), as MCAP is
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
  }
  void str(std::string_view v) {
    le<uint32_t>(static_cast<uint32_t>(v.size()));
    s.append(v);
  }
  void bytes32(std::string_view v) { str(v); }  // uint32 length + bytes
  void map(const std::map<std::string, std::string>& m) {
    std::string body;
    Out o{body};
    for (const auto& [k, v] : m) o.str(k), o.str(v);
    str(body);
  }
  /// Starts a record; returns where its length goes (patched by end_record).
  size_t begin_record(uint8_t op) {
    s.push_back(static_cast<char>(op));
    const size_t at = s.size();
    le<uint64_t>(0);
    return at;
  }
  void end_record(size_t length_at) {
    const uint64_t n = s.size() - length_at - 8;
    std::memcpy(&s[length_at], &n, 8);
  }
};

/// Reads MCAP fields from [data, data + size), which starts at file offset `base`.
struct In {
  const char* data;
  size_t size;
  uint64_t base;  // file offset of data[0], for the errors
  size_t pos = 0;
  std::string what;       // the record being read, for the errors
  std::string_view file;  // the file's path, for the errors

  [[noreturn]] void fail(const std::string& why) const {
    throw McapError(fmt::format("{}: offset {}: {}: {}", file, base + pos, what, why), base + pos);
  }
  void need(size_t n) const {
    if (size - pos < n) fail(fmt::format("{} bytes needed, {} left", n, size - pos));
  }
  template <class T>
  T le() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  std::string_view view(size_t n) {
    need(n);
    const std::string_view v(data + pos, n);
    pos += n;
    return v;
  }
  std::string str() { return std::string(view(le<uint32_t>())); }
  std::map<std::string, std::string> map() {
    const uint32_t n = le<uint32_t>();
    In body{data + pos, 0, base + pos, 0, what, file};
    need(n);
    body.size = n;
    pos += n;
    std::map<std::string, std::string> m;
    while (body.pos < body.size) {
      std::string k = body.str();
      m[std::move(k)] = body.str();
    }
    return m;
  }
  bool done() const { return pos == size; }
};

}  // namespace afford::mcap::detail
