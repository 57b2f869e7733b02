// afford_mcap (issue 20): the MCAP writer and reader round trip; a file cut short (as by SIGKILL)
// reads up to its last complete chunk and recover() makes it whole; corrupt and foreign files give
// an error naming the offset; a full disk stops the writer with an error, not a crash.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <afford/core/random.hpp>
#include <afford/mcap/mcap.hpp>

#include "test_support.hpp"

namespace {

namespace mcap = afford::mcap;
namespace fs = std::filesystem;

using afford::testing::TempDir;

// What a test wrote: the messages per channel, in order.
struct Written {
  std::vector<mcap::Message> messages;
  std::vector<std::string> topics;
};

// Three channels (two with a schema), n messages of 10 B to 20 kB from a fixed seed.
Written write_file(const std::string& path, int n, mcap::WriterOptions opt = {}) {
  opt.chunk_bytes = 64 << 10;  // many chunks
  mcap::Writer w(path, opt);
  const uint16_t s1 = w.add_schema("afford::msg::Wrench", "omgidl", "struct Wrench { double f; };");
  const uint16_t s2 = w.add_schema("afford::msg::Cloud", "omgidl", "struct Cloud { string d; };");
  Written out;
  out.topics = {"afford/ft/wrench", "afford/camera/cloud", "afford/log"};
  const uint16_t c[3] = {w.add_channel(s1, out.topics[0], "cdr", {{"reliability", "reliable"}}),
                         w.add_channel(s2, out.topics[1], "cdr"),
                         w.add_channel(0, out.topics[2], "json")};
  afford::SplitMix64 rng(42);
  for (int i = 0; i < n; ++i) {
    mcap::Message m;
    m.channel_id = c[i % 3];
    m.sequence = static_cast<uint32_t>(i);
    m.log_time_ns = 1'000'000'000ull + 1000ull * static_cast<uint64_t>(i);
    m.publish_time_ns = m.log_time_ns - 10;
    m.data.resize(10 + rng.below(20000));
    for (auto& ch : m.data) ch = static_cast<char>(rng.below(256));
    w.write(m);
    out.messages.push_back(std::move(m));
  }
  w.close();
  return out;
}

std::vector<mcap::Message> read_all(const std::string& path,
                                    std::vector<std::string>* topics = nullptr) {
  std::vector<mcap::Message> got;
  mcap::Reader r(path);
  r.read_messages([&](const mcap::Channel& c, const mcap::Schema*, const mcap::Message& m) {
    got.push_back(m);
    if (topics) topics->push_back(c.topic);
  });
  return got;
}

void expect_same(const mcap::Message& a, const mcap::Message& b) {
  EXPECT_EQ(a.channel_id, b.channel_id);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.log_time_ns, b.log_time_ns);
  EXPECT_EQ(a.publish_time_ns, b.publish_time_ns);
  EXPECT_TRUE(a.data == b.data) << "message " << a.sequence << ": data differ";
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void write_bytes(const std::string& path, const std::string& b) {
  std::ofstream(path, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

TEST(Mcap, RoundTripWithSummary) {
  for (const auto compression : {mcap::Compression::zstd, mcap::Compression::none}) {
    TempDir d;
    mcap::WriterOptions opt;
    opt.compression = compression;
    const Written w = write_file(d.file("a.mcap"), 600, opt);
    std::vector<std::string> topics;
    const auto got = read_all(d.file("a.mcap"), &topics);
    ASSERT_EQ(got.size(), w.messages.size());
    for (size_t i = 0; i < got.size(); ++i) expect_same(got[i], w.messages[i]);
    EXPECT_EQ(topics[1], "afford/camera/cloud");
    mcap::Reader r(d.file("a.mcap"));
    const auto s = r.summary();
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(s->from_index);
    EXPECT_EQ(s->statistics.message_count, 600u);
    EXPECT_GT(s->statistics.chunk_count, 10u);  // 600 x ~10 kB in 64 kB chunks
    EXPECT_EQ(s->statistics.channel_message_counts.at(0), 200u);
    EXPECT_EQ(s->statistics.message_start_time_ns, 1'000'000'000u);
    EXPECT_EQ(s->statistics.message_end_time_ns, 1'000'000'000u + 599'000u);
    ASSERT_EQ(s->channels.size(), 3u);
    EXPECT_EQ(s->channels.at(0).metadata.at("reliability"), "reliable");
    EXPECT_EQ(s->schemas.at(2).name, "afford::msg::Cloud");
    // The scan counts the same as the index says.
    const auto scanned = mcap::Reader(d.file("a.mcap")).scan();
    EXPECT_EQ(scanned.statistics.message_count, 600u);
    EXPECT_EQ(scanned.statistics.chunk_count, s->statistics.chunk_count);
  }
}

// A file cut short anywhere (SIGKILL, power loss) reads up to its last complete chunk, with an
// error naming where it stopped; recover() keeps all of those messages and indexes them.
TEST(Mcap, ACutShortFileRecoversAllButItsLastChunk) {
  TempDir d;
  const Written w = write_file(d.file("whole.mcap"), 300);
  const std::string whole = bytes_of(d.file("whole.mcap"));
  mcap::Reader full(d.file("whole.mcap"));
  const auto full_summary = full.summary();
  ASSERT_TRUE(full_summary.has_value());
  const uint32_t chunks = full_summary->statistics.chunk_count;
  for (const double at : {0.25, 0.5, 0.9}) {
    const size_t cut = static_cast<size_t>(at * static_cast<double>(whole.size()));
    write_bytes(d.file("cut.mcap"), whole.substr(0, cut));
    std::vector<mcap::Message> got;
    try {
      mcap::Reader r(d.file("cut.mcap"));
      EXPECT_FALSE(r.summary().has_value());
      r.read_messages([&](const mcap::Channel&, const mcap::Schema*, const mcap::Message& m) {
        got.push_back(m);
      });
      ADD_FAILURE() << "a file cut at " << cut << " read without an error";
    } catch (const mcap::McapError& e) {
      EXPECT_LE(e.offset(), cut) << e.what();
      EXPECT_NE(std::string(e.what()).find("offset"), std::string::npos) << e.what();
    }
    const auto rep = mcap::recover(d.file("cut.mcap"), d.file("fixed.mcap"));
    EXPECT_FALSE(rep.stopped_at.empty());
    EXPECT_EQ(rep.messages, got.size());
    EXPECT_LE(rep.valid_bytes, cut);
    // At most the chunk being written is lost: the messages kept are a prefix, and their bytes
    // reach the cut but for one chunk (64 kB), one message (<= 20 kB) and the records' own bytes
    // (random data does not compress: file offsets are about the messages' bytes).
    const auto fixed = read_all(d.file("fixed.mcap"));
    ASSERT_EQ(fixed.size(), got.size());
    size_t kept_bytes = 0;
    for (size_t i = 0; i < fixed.size(); ++i) {
      EXPECT_EQ(fixed[i].sequence, w.messages[i].sequence);
      EXPECT_TRUE(fixed[i].data == w.messages[i].data);
      kept_bytes += fixed[i].data.size();
    }
    constexpr size_t kChunk = 64 << 10, kMessage = 20010, kOverhead = 8 << 10;
    EXPECT_GE(kept_bytes + kChunk + kMessage + kOverhead, cut) << "kept " << fixed.size();
    const auto s = mcap::Reader(d.file("fixed.mcap")).summary();
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->statistics.message_count, fixed.size());
    EXPECT_LE(s->statistics.chunk_count, chunks);
  }
}

// The offset of the first data-section record with opcode op, walking the records from the magic.
size_t first_record(const std::string& b, uint8_t op) {
  for (size_t at = 8; at + 9 <= b.size();) {
    if (static_cast<uint8_t>(b[at]) == op) return at;
    uint64_t n;
    std::memcpy(&n, &b[at + 1], 8);
    at += 9 + n;
  }
  return std::string::npos;
}

TEST(Mcap, CorruptAndForeignFilesNameTheOffset) {
  TempDir d;
  write_file(d.file("a.mcap"), 60);
  std::string b = bytes_of(d.file("a.mcap"));
  // A byte flipped in the middle of the first chunk's compressed records.
  const size_t chunk = first_record(b, 0x06);
  ASSERT_NE(chunk, std::string::npos);
  std::string corrupt = b;
  corrupt[chunk + 200] = static_cast<char>(corrupt[chunk + 200] ^ 0x5a);
  write_bytes(d.file("corrupt.mcap"), corrupt);
  try {
    read_all(d.file("corrupt.mcap"));
    ADD_FAILURE() << "a corrupt chunk read without an error";
  } catch (const mcap::McapError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("CRC") != std::string::npos || what.find("zstd") != std::string::npos)
        << what;
    EXPECT_NE(what.find("offset"), std::string::npos) << what;
    EXPECT_GE(e.offset(), chunk);
  }
  // A byte flipped in a schema record (outside any chunk): the data section's CRC.
  std::string schema = b;
  schema[first_record(b, 0x03) + 20] ^= 0x01;
  write_bytes(d.file("schema.mcap"), schema);
  try {
    read_all(d.file("schema.mcap"));
    ADD_FAILURE() << "a corrupt schema record read without an error";
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find("data section CRC"), std::string::npos) << e.what();
  }
  // A record length that runs past the end of the file.
  std::string long_record = b;
  const uint64_t huge = 1ull << 40;
  std::memcpy(&long_record[chunk + 1], &huge, 8);
  write_bytes(d.file("long.mcap"), long_record);
  try {
    read_all(d.file("long.mcap"));
    ADD_FAILURE() << "a record past the end read without an error";
  } catch (const mcap::McapError& e) {
    EXPECT_EQ(e.offset(), chunk) << e.what();
    EXPECT_NE(std::string(e.what()).find("runs past the end"), std::string::npos) << e.what();
  }
  write_bytes(d.file("text.mcap"), "hello, not an mcap file\n");
  try {
    mcap::Reader r(d.file("text.mcap"));
    ADD_FAILURE() << "a text file opened as MCAP";
  } catch (const mcap::McapError& e) {
    EXPECT_EQ(e.offset(), 0u);
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mcap::recover(d.file("text.mcap"), d.file("out.mcap")), mcap::McapError);
}

// /dev/full fails every write with ENOSPC, as a full disk does.
TEST(Mcap, AFullDiskIsAnErrorThatSaysSo) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    mcap::Writer w("/dev/full");
    ADD_FAILURE() << "the header was written to /dev/full";
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

}  // namespace
