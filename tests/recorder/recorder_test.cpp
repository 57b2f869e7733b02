// afford_recorder (issue 20): samples offered from several threads at once reach the file, or are
// counted as dropped when the bounded queue is full (never both, never neither: the sequence
// numbers' gaps are the drops); the size limit and a write error (a file size limit standing in
// for a full disk) stop the recording with the reason, and the file keeps what was written.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <afford/recorder/recorder.hpp>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace mcap = afford::mcap;
using afford::recorder::Recorder;
using afford::recorder::RecorderOptions;

using afford::testing::TempDir;

// Per topic: the sequence numbers in the file.
std::map<std::string, std::vector<uint32_t>> sequences_in(const std::string& file) {
  std::map<std::string, std::vector<uint32_t>> seq;
  mcap::Reader r(file);
  r.read_messages([&](const mcap::Channel& c, const mcap::Schema* s, const mcap::Message& m) {
    EXPECT_NE(s, nullptr);
    seq[c.topic].push_back(m.sequence);
  });
  return seq;
}

TEST(Recorder, EverySampleIsWrittenOrCountedAsDropped) {
  TempDir d;
  const std::string file = d.file("r.mcap");
  RecorderOptions opt;
  opt.path = file;
  opt.max_queue_bytes = 256 << 10;  // small: the offering threads outrun it now and then
  opt.writer.chunk_bytes = 128 << 10;
  std::vector<afford::recorder::TopicCounts> counts;
  {
    Recorder rec(opt);
    const int cloud =
        rec.add_topic({"afford/camera/cloud", "afford::msg::Cloud", "struct C {};", {}});
    const int wrench =
        rec.add_topic({"afford/ft/wrench", "afford::msg::Wrench", "struct W {};", {}});
    const std::string big(50'000, 'c'), small(48, 'w');
    std::thread clouds([&] {
      for (uint64_t i = 0; i < 400; ++i)
        rec.offer(cloud, reinterpret_cast<const uint8_t*>(big.data()), big.size(), i, i);
    });
    std::thread wrenches([&] {
      for (uint64_t i = 0; i < 20'000; ++i)
        rec.offer(wrench, reinterpret_cast<const uint8_t*>(small.data()), small.size(), i, i);
    });
    clouds.join();
    wrenches.join();
    rec.stop();
    counts = rec.counts();
    EXPECT_FALSE(rec.stopped_because().has_value());
  }
  const auto seq = sequences_in(file);
  for (const auto& c : counts) {
    EXPECT_EQ(c.received, c.topic == "afford/camera/cloud" ? 400u : 20'000u);
    EXPECT_EQ(c.written + c.dropped, c.received) << c.topic;
    const auto& s = seq.at(c.topic);
    ASSERT_EQ(s.size(), c.written) << c.topic;
    // Increasing, within 0..received-1: the missing ones are exactly the drops.
    for (size_t i = 1; i < s.size(); ++i) ASSERT_LT(s[i - 1], s[i]) << c.topic;
    EXPECT_LT(s.back(), c.received);
    std::printf("%s: %lu received, %lu written, %lu dropped\n", c.topic.c_str(), c.received,
                c.written, c.dropped);
  }
}

TEST(Recorder, TheSizeLimitStopsTheRecordingAndSaysSo) {
  TempDir d;
  RecorderOptions opt;
  opt.path = d.file("r.mcap");
  opt.max_file_bytes = 1 << 20;
  opt.writer.chunk_bytes = 64 << 10;
  opt.writer.compression = mcap::Compression::none;
  Recorder rec(opt);
  const int t = rec.add_topic({"t", "T", "struct T {};", {}});
  const std::string data(10'000, 'x');
  for (int i = 0; i < 500; ++i)
    rec.offer(t, reinterpret_cast<const uint8_t*>(data.data()), data.size(), 0, 0);
  rec.stop();
  ASSERT_TRUE(rec.stopped_because().has_value());
  EXPECT_NE(rec.stopped_because()->find("size limit"), std::string::npos);
  EXPECT_GE(rec.bytes_written(), 1u << 20);
  EXPECT_LT(rec.bytes_written(), (1u << 20) + (200u << 10));  // one chunk more at most
  const auto c = rec.counts().at(0);
  EXPECT_EQ(c.written + c.dropped, 500u);
  EXPECT_GT(c.dropped, 0u);
  EXPECT_EQ(sequences_in(opt.path).at("t").size(), c.written);  // closed whole, with its summary
}

// A write error mid-recording: in a child process whose file size limit (RLIMIT_FSIZE) makes
// write(2) fail with EFBIG past 300 kB, as a full disk fails with ENOSPC.
TEST(Recorder, AWriteErrorStopsTheRecordingAndKeepsWhatWasWritten) {
  TempDir d;
  const std::string file = d.file("r.mcap");
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{300 << 10, 300 << 10};
    setrlimit(RLIMIT_FSIZE, &lim);
    RecorderOptions opt;
    opt.path = file;
    opt.writer.chunk_bytes = 32 << 10;
    opt.writer.compression = mcap::Compression::none;
    Recorder rec(opt);
    const int t = rec.add_topic({"t", "T", "struct T {};", {}});
    const std::string data(4'000, 'x');
    for (int i = 0; i < 200; ++i)
      rec.offer(t, reinterpret_cast<const uint8_t*>(data.data()), data.size(), 0, 0);
    try {
      rec.stop();
    } catch (const mcap::McapError&) {
      // The summary could not be written either: the file stays cut short.
    }
    const auto why = rec.stopped_because();
    _exit(why && why->find("File too large") != std::string::npos ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the recorder did not report the write error";
  const auto rep = mcap::recover(file, d.file("fixed.mcap"));
  EXPECT_GT(rep.messages, 50u);  // ~75 messages fit in 300 kB
  EXPECT_LT(rep.messages, 200u);
  EXPECT_FALSE(rep.stopped_at.empty());
}

}  // namespace
