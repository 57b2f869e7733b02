// The MCAP reader and recover() (mcap.hpp): records read with pread(2), one at a time.
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include "records.hpp"

namespace afford::mcap {

using detail::In;

namespace {

// Larger records are refused rather than allocated (a corrupt length): a chunk holds a few MB.
constexpr uint64_t kMaxRecordBytes = uint64_t{1} << 32;

Message message_of(In& in) {
  Message m;
  m.channel_id = in.le<uint16_t>();
  m.sequence = in.le<uint32_t>();
  m.log_time_ns = in.le<uint64_t>();
  m.publish_time_ns = in.le<uint64_t>();
  m.data = std::string(in.view(in.size - in.pos));
  return m;
}

Schema schema_of(In& in) {
  Schema s;
  s.id = in.le<uint16_t>();
  s.name = in.str();
  s.encoding = in.str();
  s.data = in.str();
  return s;
}

Channel channel_of(In& in) {
  Channel c;
  c.id = in.le<uint16_t>();
  c.schema_id = in.le<uint16_t>();
  c.topic = in.str();
  c.message_encoding = in.str();
  c.metadata = in.map();
  return c;
}

}  // namespace

struct Reader::Impl {
  std::string path;
  detail::Fd file;
  uint64_t size = 0;
  uint64_t valid_end = 0;  // end of the last complete record read
  uint32_t chunks = 0;     // chunks decoded whole

  std::string read_at(uint64_t at, uint64_t n) const {
    std::string buf(n, '\0');
    for (uint64_t done = 0; done < n;) {
      const ssize_t r =
          ::pread(file.fd, buf.data() + done, n - done, static_cast<off_t>(at + done));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0)
        throw McapError(fmt::format("{}: offset {}: cannot read {} bytes: {}", path, at + done,
                                    n - done, r < 0 ? std::strerror(errno) : "end of file"),
                        at + done);
      done += static_cast<uint64_t>(r);
    }
    return buf;
  }

  // The record at `at`: its opcode and content; throws naming the offset when it is cut short.
  std::pair<uint8_t, std::string> record_at(uint64_t at) const {
    if (size - at < detail::kRecordPrefix)
      throw McapError(fmt::format("{}: offset {}: truncated record header ({} bytes left)", path,
                                  at, size - at),
                      at);
    const std::string prefix = read_at(at, detail::kRecordPrefix);
    uint64_t n;
    std::memcpy(&n, prefix.data() + 1, 8);
    const auto op = static_cast<uint8_t>(prefix[0]);
    if (n > kMaxRecordBytes || n > size - at - detail::kRecordPrefix)
      throw McapError(fmt::format("{}: offset {}: record 0x{:02x} of {} bytes runs past the end "
                                  "of the file ({} bytes)",
                                  path, at, op, n, size),
                      at);
    return {op, read_at(at + detail::kRecordPrefix, n)};
  }

  // A chunk's records, decompressed and checked against its size and CRC.
  std::string chunk_records(const std::string& content, uint64_t at) const {
    In in{content.data(), content.size(), at + detail::kRecordPrefix, 0, "chunk", path};
    in.le<uint64_t>();
    in.le<uint64_t>();
    const uint64_t raw_size = in.le<uint64_t>();
    const uint32_t crc = in.le<uint32_t>();
    const std::string compression = in.str();
    const std::string_view payload = in.view(in.le<uint64_t>());
    std::string raw;
    if (compression.empty()) {
      raw = std::string(payload);
    } else if (compression == "zstd") {
      if (raw_size > kMaxRecordBytes) in.fail("implausible uncompressed size");
      raw.resize(raw_size);
      const size_t n = ZSTD_decompress(raw.data(), raw.size(), payload.data(), payload.size());
      if (ZSTD_isError(n)) in.fail(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
      raw.resize(n);
    } else {
      in.fail(fmt::format("compression '{}' is not supported (zstd or none)", compression));
    }
    if (raw.size() != raw_size)
      in.fail(fmt::format("{} bytes uncompressed, the chunk says {}", raw.size(), raw_size));
    const uint32_t actual = detail::crc32_of(0, raw);
    if (crc != 0 && actual != crc)
      in.fail(fmt::format("CRC 0x{:08x} of the records, the chunk says 0x{:08x}", actual, crc));
    return raw;
  }
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.path = path;
  r.file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (r.file.fd < 0)
    throw McapError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  struct stat st {};
  if (::fstat(r.file.fd, &st) != 0)
    throw McapError(fmt::format("{}: cannot stat: {}", path, std::strerror(errno)));
  r.size = static_cast<uint64_t>(st.st_size);
  if (r.size < sizeof detail::kMagic ||
      r.read_at(0, sizeof detail::kMagic) != std::string(detail::kMagic, sizeof detail::kMagic))
    throw McapError(fmt::format("{}: offset 0: not an MCAP file (no MCAP magic)", path), 0);
  r.valid_end = sizeof detail::kMagic;
}

Reader::~Reader() = default;

uint64_t Reader::file_size() const {
  return impl_->size;
}
uint64_t Reader::valid_bytes() const {
  return impl_->valid_end;
}
uint32_t Reader::chunks_read() const {
  return impl_->chunks;
}

void Reader::read_messages(const OnMessage& on_message) {
  Impl& r = *impl_;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  // One record (at file offset `at`, or inside a chunk whose records start there).
  const auto handle = [&](uint8_t op, In& in) {
    if (op == detail::kSchema) {
      Schema s = schema_of(in);
      schemas[s.id] = std::move(s);
    } else if (op == detail::kChannel) {
      Channel c = channel_of(in);
      if (c.schema_id != 0 && !schemas.count(c.schema_id))
        in.fail(fmt::format("channel {} names schema {}, not seen before", c.id, c.schema_id));
      channels[c.id] = std::move(c);
    } else if (op == detail::kMessage) {
      const Message m = message_of(in);
      const auto c = channels.find(m.channel_id);
      if (c == channels.end())
        in.fail(fmt::format("message on channel {}, not seen before", m.channel_id));
      const auto sc = schemas.find(c->second.schema_id);
      on_message(c->second, sc == schemas.end() ? nullptr : &sc->second, m);
    }
  };
  // The data section's CRC, from the magic up to the data end record, which carries it.
  uint32_t data_crc = detail::crc32_of(0, std::string_view(detail::kMagic, sizeof detail::kMagic));
  for (uint64_t at = sizeof detail::kMagic; at < r.size;) {
    auto [op, content] = r.record_at(at);
    if (op == detail::kDataEnd || op == detail::kFooter) {
      r.valid_end = at;
      if (op == detail::kDataEnd && content.size() >= 4) {
        uint32_t stated;
        std::memcpy(&stated, content.data(), 4);
        if (stated != 0 && stated != data_crc)
          throw McapError(fmt::format("{}: offset {}: data section CRC 0x{:08x}, the data end "
                                      "record says 0x{:08x}",
                                      r.path, at, data_crc, stated),
                          at);
      }
      return;
    }
    std::string prefix(1, static_cast<char>(op));
    detail::Out{prefix}.le<uint64_t>(content.size());
    data_crc = detail::crc32_of(detail::crc32_of(data_crc, prefix), content);
    In in{content.data(),
          content.size(),
          at + detail::kRecordPrefix,
          0,
          fmt::format("record 0x{:02x}", op),
          r.path};
    if (op == detail::kChunk) {
      const std::string raw = r.chunk_records(content, at);
      // The records' offsets are within the uncompressed chunk: name the chunk's.
      for (size_t pos = 0; pos < raw.size();) {
        In rec{raw.data() + pos, raw.size() - pos, at, 0, "a record in the chunk", r.path};
        const auto inner = rec.le<uint8_t>();
        const uint64_t n = rec.le<uint64_t>();
        In body{raw.data() + pos + detail::kRecordPrefix, 0, at, 0, rec.what, r.path};
        rec.need(n);
        body.size = n;
        handle(inner, body);
        pos += detail::kRecordPrefix + n;
      }
      ++r.chunks;
    } else {
      handle(op, in);
    }
    at += detail::kRecordPrefix + content.size();
    r.valid_end = at;
  }
  throw McapError(fmt::format("{}: offset {}: the file ends without a data end or footer record "
                              "(a recording cut short: afford bag recover makes it whole)",
                              r.path, r.size),
                  r.size);
}

Summary Reader::scan(std::string* damage) {
  Summary s;
  const auto add = [&](const Channel& c, const Schema* sc, const Message& m) {
    s.channels[c.id] = c;
    if (sc) s.schemas[sc->id] = *sc;
    detail::count(s.statistics, m);
  };
  if (damage) damage->clear();
  try {
    read_messages(add);
  } catch (const McapError& e) {
    if (!damage) throw;
    *damage = e.what();
  }
  s.statistics.chunk_count = impl_->chunks;
  return s;
}

std::optional<Summary> Reader::summary() {
  Impl& r = *impl_;
  constexpr uint64_t kFooterRecord = detail::kRecordPrefix + 20;
  if (r.size < sizeof detail::kMagic * 2 + kFooterRecord) return std::nullopt;
  const uint64_t footer_at = r.size - sizeof detail::kMagic - kFooterRecord;
  const std::string tail = r.read_at(footer_at, kFooterRecord + sizeof detail::kMagic);
  if (tail.compare(kFooterRecord, sizeof detail::kMagic, detail::kMagic, sizeof detail::kMagic) !=
          0 ||
      static_cast<uint8_t>(tail[0]) != detail::kFooter)
    return std::nullopt;
  In f{tail.data() + detail::kRecordPrefix,
       20,
       footer_at + detail::kRecordPrefix,
       0,
       "footer",
       r.path};
  const uint64_t start = f.le<uint64_t>(), offsets_start = f.le<uint64_t>();
  const uint32_t crc = f.le<uint32_t>();
  if (start == 0) return std::nullopt;
  if (start > footer_at || offsets_start > footer_at) f.fail("summary offsets past the footer");
  std::string summary = r.read_at(start, footer_at - start);
  summary.append(tail, 0, detail::kRecordPrefix + 16);
  const uint32_t actual = detail::crc32_of(0, summary);
  if (crc != 0 && actual != crc)
    f.fail(fmt::format("summary CRC 0x{:08x}, the footer says 0x{:08x}", actual, crc));
  Summary s;
  s.from_index = true;
  for (uint64_t pos = 0; pos < (offsets_start ? offsets_start : footer_at) - start;) {
    In rec{summary.data() + pos, summary.size() - pos, start + pos, 0, "summary record", r.path};
    const auto op = rec.le<uint8_t>();
    const uint64_t n = rec.le<uint64_t>();
    rec.need(n);
    In body{summary.data() + pos + detail::kRecordPrefix,
            n,
            start + pos + detail::kRecordPrefix,
            0,
            rec.what,
            r.path};
    if (op == detail::kSchema) {
      Schema sc = schema_of(body);
      s.schemas[sc.id] = std::move(sc);
    } else if (op == detail::kChannel) {
      Channel c = channel_of(body);
      s.channels[c.id] = std::move(c);
    } else if (op == detail::kStatistics) {
      Statistics& st = s.statistics;
      st.message_count = body.le<uint64_t>();
      body.le<uint16_t>();
      body.le<uint32_t>();
      body.le<uint32_t>();
      body.le<uint32_t>();
      st.chunk_count = body.le<uint32_t>();
      st.message_start_time_ns = body.le<uint64_t>();
      st.message_end_time_ns = body.le<uint64_t>();
      In counts{body.data + body.pos, 0, body.base + body.pos, 0, body.what, r.path};
      counts.size = body.le<uint32_t>();
      counts.data = body.data + body.pos;
      body.need(counts.size);
      while (counts.pos < counts.size) {
        const auto id = counts.le<uint16_t>();
        st.channel_message_counts[id] = counts.le<uint64_t>();
      }
    }
    pos += detail::kRecordPrefix + n;
  }
  return s;
}

RecoverReport recover(const std::string& in, const std::string& out, WriterOptions options) {
  Reader reader(in);
  Writer writer(out, std::move(options));
  std::map<uint16_t, uint16_t> schema_ids, channel_ids;  // the input's -> the output's
  RecoverReport rep;
  rep.input_bytes = reader.file_size();
  const auto copy = [&](const Channel& c, const Schema* sc, const Message& m) {
    auto ch = channel_ids.find(c.id);
    if (ch == channel_ids.end()) {
      uint16_t schema = 0;
      if (sc) {
        auto s = schema_ids.find(sc->id);
        if (s == schema_ids.end())
          s = schema_ids.emplace(sc->id, writer.add_schema(sc->name, sc->encoding, sc->data)).first;
        schema = s->second;
      }
      ch = channel_ids
               .emplace(c.id, writer.add_channel(schema, c.topic, c.message_encoding, c.metadata))
               .first;
    }
    Message moved = m;
    moved.channel_id = ch->second;
    writer.write(moved);
    ++rep.messages;
  };
  try {
    reader.read_messages(copy);
  } catch (const McapError& e) {
    rep.stopped_at = e.what();
  }
  rep.valid_bytes = reader.valid_bytes();
  rep.chunks = reader.chunks_read();
  writer.close();
  return rep;
}

}  // namespace afford::mcap
