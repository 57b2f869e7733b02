// The MCAP writer (mcap.hpp): records built in memory, one chunk at a time, written by write(2).
#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include "records.hpp"

namespace afford::mcap {

using detail::crc32_of;
using detail::Out;

namespace {

// The library string of the Header record.
constexpr const char* kLibrary = "afford_mcap";

struct ChunkIndexEntry {
  uint64_t start_ns, end_ns, offset, length;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length, compressed_size, uncompressed_size;
  std::string compression;
};

}  // namespace

struct Writer::Impl {
  std::string path;
  WriterOptions options;
  detail::Fd file;
  uint64_t offset = 0;  // bytes written to the file
  uint32_t data_crc = 0;
  bool closed = false;
  std::vector<Schema> schemas;
  std::map<uint16_t, Channel> channels;
  Statistics stats;
  // The open chunk: its records, time range and per-channel (log time, offset) index.
  std::string chunk;
  uint64_t chunk_start_ns = 0, chunk_end_ns = 0;
  std::chrono::steady_clock::time_point chunk_opened;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index;
  std::vector<ChunkIndexEntry> chunk_indexes;

  // Writes bytes to the file; a failed write (a full disk) throws, the file keeps what it had.
  void put(std::string_view bytes) {
    const uint64_t at = offset;
    for (size_t done = 0; done < bytes.size();) {
      const ssize_t n = ::write(file.fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        throw McapError(fmt::format("{}: cannot write {} bytes at byte {}: {}", path, bytes.size(),
                                    at, n < 0 ? std::strerror(errno) : "no progress"));
      }
      done += static_cast<size_t>(n);
    }
    offset += bytes.size();
  }
  // Data-section bytes also go into the data section's CRC.
  void put_data(std::string_view bytes) {
    put(bytes);
    data_crc = crc32_of(data_crc, bytes);
  }

  static void schema_record(std::string& s, const Schema& sc) {
    Out o{s};
    const size_t at = o.begin_record(detail::kSchema);
    o.le<uint16_t>(sc.id);
    o.str(sc.name);
    o.str(sc.encoding);
    o.bytes32(sc.data);
    o.end_record(at);
  }
  static void channel_record(std::string& s, const Channel& c) {
    Out o{s};
    const size_t at = o.begin_record(detail::kChannel);
    o.le<uint16_t>(c.id);
    o.le<uint16_t>(c.schema_id);
    o.str(c.topic);
    o.str(c.message_encoding);
    o.map(c.metadata);
    o.end_record(at);
  }

  std::string compress(const std::string& raw) const {
    if (options.compression == Compression::none) return raw;
    std::string out(ZSTD_compressBound(raw.size()), '\0');
    const size_t n =
        ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), options.zstd_level);
    if (ZSTD_isError(n)) throw McapError(fmt::format("{}: zstd: {}", path, ZSTD_getErrorName(n)));
    out.resize(n);
    return out;
  }

  // Writes the open chunk and its message indexes; remembers its chunk index.
  void flush_chunk() {
    if (chunk.empty()) return;
    const std::string payload = compress(chunk);
    std::string head;
    Out o{head};
    o.s.push_back(static_cast<char>(detail::kChunk));
    const std::string compression = options.compression == Compression::zstd ? "zstd" : "";
    o.le<uint64_t>(8 + 8 + 8 + 4 + 4 + compression.size() + 8 + payload.size());
    o.le<uint64_t>(chunk_start_ns);
    o.le<uint64_t>(chunk_end_ns);
    o.le<uint64_t>(chunk.size());
    o.le<uint32_t>(crc32_of(0, chunk));
    o.str(compression);
    o.le<uint64_t>(payload.size());
    ChunkIndexEntry ci{
        chunk_start_ns, chunk_end_ns, offset,     head.size() + payload.size(), {}, 0,
        payload.size(), chunk.size(), compression};
    put_data(head);
    put_data(payload);
    std::string indexes;
    for (const auto& [channel, entries] : chunk_index) {
      ci.message_index_offsets[channel] = offset + indexes.size();
      Out x{indexes};
      const size_t at = x.begin_record(detail::kMessageIndex);
      x.le<uint16_t>(channel);
      x.le<uint32_t>(static_cast<uint32_t>(entries.size() * 16));
      for (const auto& [t, off] : entries) x.le<uint64_t>(t), x.le<uint64_t>(off);
      x.end_record(at);
    }
    ci.message_index_length = indexes.size();
    put_data(indexes);
    chunk_indexes.push_back(std::move(ci));
    ++stats.chunk_count;
    chunk.clear();
    chunk_index.clear();
  }

  void statistics_record(std::string& s) const {
    Out o{s};
    const size_t at = o.begin_record(detail::kStatistics);
    o.le<uint64_t>(stats.message_count);
    o.le<uint16_t>(static_cast<uint16_t>(schemas.size()));
    o.le<uint32_t>(static_cast<uint32_t>(channels.size()));
    o.le<uint32_t>(0);  // attachments
    o.le<uint32_t>(0);  // metadata
    o.le<uint32_t>(stats.chunk_count);
    o.le<uint64_t>(stats.message_start_time_ns);
    o.le<uint64_t>(stats.message_end_time_ns);
    std::string counts;
    Out c{counts};
    for (const auto& [id, n] : stats.channel_message_counts) c.le<uint16_t>(id), c.le<uint64_t>(n);
    o.bytes32(counts);
    o.end_record(at);
  }

  static void chunk_index_record(std::string& s, const ChunkIndexEntry& ci) {
    Out o{s};
    const size_t at = o.begin_record(detail::kChunkIndex);
    o.le<uint64_t>(ci.start_ns);
    o.le<uint64_t>(ci.end_ns);
    o.le<uint64_t>(ci.offset);
    o.le<uint64_t>(ci.length);
    std::string offsets;
    Out m{offsets};
    for (const auto& [id, off] : ci.message_index_offsets) m.le<uint16_t>(id), m.le<uint64_t>(off);
    o.bytes32(offsets);
    o.le<uint64_t>(ci.message_index_length);
    o.str(ci.compression);
    o.le<uint64_t>(ci.compressed_size);
    o.le<uint64_t>(ci.uncompressed_size);
    o.end_record(at);
  }

  // The summary section (schemas, channels, statistics, chunk indexes in groups), its summary
  // offsets, the footer and the closing magic.
  void write_summary() {
    const uint64_t summary_start = offset;
    std::string summary;
    std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;  // opcode, start, length
    const auto group = [&](uint8_t op, auto&& records) {
      const size_t before = summary.size();
      records();
      if (summary.size() > before)
        groups.emplace_back(op, summary_start + before, summary.size() - before);
    };
    group(detail::kSchema, [&] {
      for (const auto& sc : schemas) schema_record(summary, sc);
    });
    group(detail::kChannel, [&] {
      for (const auto& [id, c] : channels) channel_record(summary, c);
    });
    group(detail::kStatistics, [&] { statistics_record(summary); });
    group(detail::kChunkIndex, [&] {
      for (const auto& ci : chunk_indexes) chunk_index_record(summary, ci);
    });
    const uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& [op, start, length] : groups) {
      Out o{summary};
      const size_t at = o.begin_record(detail::kSummaryOffset);
      o.le<uint8_t>(op);
      o.le<uint64_t>(start);
      o.le<uint64_t>(length);
      o.end_record(at);
    }
    Out o{summary};
    o.s.push_back(static_cast<char>(detail::kFooter));
    o.le<uint64_t>(20);
    o.le<uint64_t>(summary_start);
    o.le<uint64_t>(summary_offset_start);
    // The CRC covers the summary, the summary offsets and the footer up to this field.
    o.le<uint32_t>(crc32_of(0, summary));
    summary.append(detail::kMagic, sizeof detail::kMagic);
    put(summary);
  }
};

Writer::Writer(const std::string& path, WriterOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.path = path;
  w.options = std::move(options);
  w.file.fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (w.file.fd < 0)
    throw McapError(fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
  std::string head(detail::kMagic, sizeof detail::kMagic);
  Out o{head};
  const size_t at = o.begin_record(detail::kHeader);
  o.str(w.options.profile);
  o.str(kLibrary);
  o.end_record(at);
  w.put_data(head);
}

Writer::~Writer() {
  try {
    close();
  } catch (const McapError&) {
    // Reported by an explicit close(); a destructor must not throw.
  }
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                            const std::string& data) {
  Impl& w = *impl_;
  const Schema sc{static_cast<uint16_t>(w.schemas.size() + 1), name, encoding, data};
  std::string rec;
  Impl::schema_record(rec, sc);
  w.put_data(rec);
  w.schemas.push_back(sc);
  return sc.id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic,
                             const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  Impl& w = *impl_;
  if (schema_id > w.schemas.size())
    throw McapError(fmt::format("{}: channel {}: no schema {}", w.path, topic, schema_id));
  const Channel c{static_cast<uint16_t>(w.channels.size()), schema_id, topic, message_encoding,
                  metadata};
  std::string rec;
  Impl::channel_record(rec, c);
  w.put_data(rec);
  w.channels[c.id] = c;
  return c.id;
}

void Writer::write(const Message& m) {
  Impl& w = *impl_;
  if (w.closed) throw McapError(fmt::format("{}: write after close", w.path));
  if (!w.channels.count(m.channel_id))
    throw McapError(fmt::format("{}: message on unknown channel {}", w.path, m.channel_id));
  if (w.chunk.empty()) {
    w.chunk_start_ns = w.chunk_end_ns = m.log_time_ns;
    w.chunk_opened = std::chrono::steady_clock::now();
  }
  w.chunk_start_ns = std::min(w.chunk_start_ns, m.log_time_ns);
  w.chunk_end_ns = std::max(w.chunk_end_ns, m.log_time_ns);
  w.chunk_index[m.channel_id].emplace_back(m.log_time_ns, w.chunk.size());
  Out o{w.chunk};
  const size_t at = o.begin_record(detail::kMessage);
  o.le<uint16_t>(m.channel_id);
  o.le<uint32_t>(m.sequence);
  o.le<uint64_t>(m.log_time_ns);
  o.le<uint64_t>(m.publish_time_ns);
  o.s.append(m.data);
  o.end_record(at);
  detail::count(w.stats, m);
  if (w.chunk.size() >= w.options.chunk_bytes) w.flush_chunk();
}

void Writer::close() {
  Impl& w = *impl_;
  if (w.closed) return;
  w.closed = true;  // a failure below leaves a file cut short, which recover() makes whole
  w.flush_chunk();
  std::string end;
  Out o{end};
  const size_t at = o.begin_record(detail::kDataEnd);
  o.le<uint32_t>(w.data_crc);
  o.end_record(at);
  w.put(end);
  w.write_summary();
}

void Writer::flush() {
  if (impl_->closed) throw McapError(fmt::format("{}: flush after close", impl_->path));
  impl_->flush_chunk();
}

double Writer::open_chunk_age_s() const {
  if (impl_->chunk.empty()) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->chunk_opened)
      .count();
}

uint64_t Writer::bytes_written() const {
  return impl_->offset;
}
const Statistics& Writer::statistics() const {
  return impl_->stats;
}

}  // namespace afford::mcap
