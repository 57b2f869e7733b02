#pragma once
// MCAP (https://mcap.dev/spec, major version 0): a writer and a reader of the container format
// rosbag2 and Foxglove use. Written here because Debian 12 packages no MCAP library (issue 20);
// it has no DDS in it. The writer chunks messages, compresses each chunk with zstd, indexes the
// messages per channel, and on close() writes the summary (schemas, channels, statistics, chunk
// indexes) and the footer. A file cut short (a crash, a full disk) stays readable up to its last
// complete chunk; recover() rewrites such a file whole.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace afford::mcap {

/// A malformed, truncated or unwritable file; what() names the file and, when reading, the byte
/// offset of the record at fault.
class McapError : public std::runtime_error {
 public:
  McapError(const std::string& what, uint64_t offset = kNoOffset)
      : std::runtime_error(what), offset_(offset) {}
  static constexpr uint64_t kNoOffset = ~uint64_t{0};
  /// The offset of the record at fault (kNoOffset: none, e.g. a write error).
  uint64_t offset() const { return offset_; }

 private:
  uint64_t offset_;
};

struct Schema {
  uint16_t id = 0;
  std::string name;      ///< e.g. the IDL type, afford::msg::Wrench
  std::string encoding;  ///< e.g. omgidl
  std::string data;      ///< e.g. the self-contained IDL text
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic;
  std::string message_encoding;  ///< e.g. cdr
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;      ///< when it was received (recorded)
  uint64_t publish_time_ns = 0;  ///< when it was sent
  std::string data;
};

enum class Compression { none, zstd };

struct WriterOptions {
  std::string profile;            ///< the Header's profile ("" for none)
  size_t chunk_bytes = 4u << 20;  ///< a chunk is closed when its records reach this size
  Compression compression = Compression::zstd;
  int zstd_level = 1;  ///< fast: a recorder must keep up (zstd's levels 1-19)
};

/// Statistics of a file (its Statistics record, or counted while reading).
struct Statistics {
  uint64_t message_count = 0;
  uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  uint32_t chunk_count = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

/// Writes one MCAP file. Not thread-safe: one writer per recording thread.
class Writer {
 public:
  /// Creates (truncates) path; throws McapError when it cannot.
  Writer(const std::string& path, WriterOptions options = {});
  ~Writer();  ///< close()s, swallowing errors: call close() to see them
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Registers a schema (written at once, outside any chunk) and returns its id (from 1).
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  /// Registers a channel on a schema (0: none) and returns its id (from 0).
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// Appends a message to the open chunk (closing the chunk when it is full). Throws McapError on
  /// an unknown channel or a failed write (the file keeps every chunk written before).
  void write(const Message& m);
  /// Writes the open chunk now (a recorder bounds what a crash loses in time, not only in bytes).
  void flush();
  /// Seconds since the open chunk's first message was written (0: no open chunk).
  double open_chunk_age_s() const;
  /// Closes the open chunk, writes the data end, the summary and the footer. Idempotent.
  void close();

  uint64_t bytes_written() const;  ///< to the file so far (the open chunk not included)
  const Statistics& statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The summary of a file: from its summary section, or rebuilt by a linear scan.
struct Summary {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  Statistics statistics;
  bool from_index = false;  ///< true: read from the file's summary section
};

/// Reads one MCAP file, record by record (memory stays bounded by one chunk).
class Reader {
 public:
  /// Opens path and checks its magic; throws McapError.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Called per message with its channel and the channel's schema (nullptr: none).
  using OnMessage = std::function<void(const Channel&, const Schema*, const Message&)>;
  /// Every message in file order, with the schemas and channels seen before it. Verifies the
  /// chunks' CRCs; throws McapError naming the offset of the first bad or truncated record (the
  /// messages before it have been passed on).
  void read_messages(const OnMessage& on_message);
  /// The file's summary section when it has one (nullopt otherwise: an unfinished recording).
  std::optional<Summary> summary();
  /// The summary by a full scan (counts every message; schemas and channels as found). With
  /// `damage`, a file cut short or corrupt is scanned up to where it stops and *damage says why
  /// (empty when whole); without, that throws McapError.
  Summary scan(std::string* damage = nullptr);
  uint64_t file_size() const;
  /// The end of the last complete data-section record read_messages() got to.
  uint64_t valid_bytes() const;
  /// The chunks read_messages() decoded whole.
  uint32_t chunks_read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What recover() kept of a file cut short.
struct RecoverReport {
  uint64_t messages = 0;     ///< messages copied
  uint32_t chunks = 0;       ///< complete chunks read
  uint64_t valid_bytes = 0;  ///< of the input, up to the end of its last complete record
  uint64_t input_bytes = 0;
  std::string stopped_at;  ///< why the scan stopped ("" when the input was whole)
};

/// Rewrites `in` (whole or cut short, e.g. by SIGKILL) as a whole file `out`: every message of
/// every complete chunk, with its schemas and channels, a new index and summary. Throws McapError
/// when `in` is no MCAP file at all.
RecoverReport recover(const std::string& in, const std::string& out, WriterOptions options = {});

}  // namespace afford::mcap
