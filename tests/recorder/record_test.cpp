// Issue 20: `afford record` and `afford play` over DDS. A Primitives message with every member set
// is published three times while the recorder runs; the file holds three messages on that topic
// with the writer's QoS as metadata, and Foxglove's own OMG IDL reader, given only the schema in
// the file, decodes each to the same field values as the project's JSON (so the schema is
// self-contained). Replayed under another name, `afford topic echo` gets the same three, no sooner
// than the recording took.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <afford/mcap/mcap.hpp>

#include "sample_messages.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using afford::testing::bin;
using afford::testing::Child;
using afford::testing::kPrimitives;
using afford::testing::run;
using namespace std::chrono_literals;

TEST(Record, ATopicIntoAFileThatFoxglovesReaderDecodesAndPlayReplays) {
  const afford::testing::TempDir tmp("record_test");
  const fs::path& dir = tmp.path();
  const std::string file = (dir / "run.mcap").string();
  const std::string topic = "test/record/primitives";
  Child rec({bin("afford"), "record", topic, "-o", file, "--duration", "120"});
  // topic pub waits for the recorder's reader, which comes once the recorder has seen its writer;
  // reliable: flushed to the reader before it exits.
  const auto pub = run({bin("afford"), "topic", "pub", topic, "afford::msg::Primitives",
                        kPrimitives, "--count", "3", "--rate", "20", "--wait", "60"},
                       90s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_NE(pub.out.find("(1 subscriber(s))"), std::string::npos) << pub.out;
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(60s), 0) << rec.stderr_text();
  EXPECT_NE(rec.stderr_text().find("recording '" + topic + "' (afford::msg::Primitives)"),
            std::string::npos)
      << rec.stderr_text();

  const auto info = run({bin("afford"), "bag", "info", "--json", file}, 30s);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  ASSERT_EQ(j["channels"].size(), 1u) << info.out;
  const auto& ch = j["channels"][0];
  EXPECT_EQ(ch["topic"], topic);
  EXPECT_EQ(ch["type"], "afford::msg::Primitives");
  EXPECT_EQ(ch["encoding"], "cdr");
  EXPECT_EQ(ch["messages"].get<int>(), 3);
  EXPECT_EQ(ch["metadata"]["reliability"], "reliable");
  EXPECT_EQ(ch["metadata"]["durability"], "transient_local");

  // `afford bag export`: every field, as the project's JSON renders it.
  const auto exported = run({bin("afford"), "bag", "export", file, topic, "--json"}, 30s);
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  {
    std::istringstream lines(exported.out);
    int n = 0;
    for (std::string line; std::getline(lines, line); ++n)
      EXPECT_EQ(nlohmann::json::parse(line), nlohmann::json::parse(kPrimitives))
          << "exported " << n;
    EXPECT_EQ(n, 3) << exported.out;
  }

  // Replayed (remapped): the same samples, at the recorded timing.
  Child echo(
      {bin("afford"), "topic", "echo", topic + "/replayed", "-n", "3", "--json", "--wait", "60"});
  const auto t0 = std::chrono::steady_clock::now();
  const auto play = run(
      {bin("afford"), "play", file, "--remap", topic + ":=" + topic + "/replayed", "--wait", "60"},
      90s);
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(play.exit_code, 0) << play.err;
  EXPECT_NE(play.out.find("3 messages replayed"), std::string::npos) << play.out;
  EXPECT_GE(took_s, j["duration_s"].get<double>()) << "faster than recorded";
  ASSERT_EQ(echo.wait(60s), 0) << echo.stderr_text();
  const auto sent = nlohmann::json::parse(kPrimitives);
  std::istringstream echoed(echo.stdout_text());
  int replayed = 0;
  for (std::string line; std::getline(echoed, line); ++replayed)
    EXPECT_EQ(nlohmann::json::parse(line), sent) << "replayed message " << replayed;
  EXPECT_EQ(replayed, 3) << echo.stdout_text();

  const std::string web = AFFORD_VIEWER_WEB;
  if (!fs::exists(web + "/node_modules/@foxglove/omgidl-serialization")) {
    GTEST_SKIP() << "no " << web << "/node_modules (scripts/install-deps.sh: npm ci)";
  }
  const auto decoded =
      run({"node", std::string(AFFORD_TESTS_DIR) + "/recorder/mcap_export.mjs", file, topic}, 60s,
          {{"AFFORD_VIEWER_WEB", web}});
  ASSERT_EQ(decoded.exit_code, 0) << decoded.err;
  std::istringstream lines(decoded.out);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    const auto got = nlohmann::json::parse(line);
    EXPECT_EQ(got, sent) << "message " << n << ":\nsent:\n"
                         << sent.dump(2) << "\ngot:\n"
                         << got.dump(2);
  }
  EXPECT_EQ(n, 3) << decoded.out;
}

// SIGKILL of the recorder mid-recording (200 Hz of Pose): the file on disk reads up to its last
// complete chunk (a chunk is written at least every second), and `afford bag recover` makes it
// whole: every message up to there, with no gap in the sequence numbers, so only the tail is lost.
TEST(Record, SigkillLosesOnlyTheLastChunkAndRecoverMakesTheFileWhole) {
  const afford::testing::TempDir tmp("record_kill");
  const std::string file = tmp.file("killed.mcap");
  const std::string topic = "test/record/fast";
  Child rec({bin("afford"), "record", topic, "-o", file, "--duration", "120"});
  Child pub({bin("afford"), "topic", "pub", topic, "afford::msg::Pose", "{position: {x: 2.5}}",
             "--count", "0", "--rate", "200", "--wait", "60"});
  // What a reader of the file sees so far (complete chunks only).
  const auto readable = [&] {
    std::string damage;
    try {
      return afford::mcap::Reader(file).scan(&damage).statistics.message_count;
    } catch (const afford::mcap::McapError&) {
      return uint64_t{0};  // not created yet
    }
  };
  uint64_t seen = 0;
  ASSERT_TRUE(afford::testing::eventually([&] { return (seen = readable()) >= 400; }, 90s))
      << "the file held " << seen << " messages\n"
      << rec.stderr_text();
  rec.signal(SIGKILL);
  EXPECT_EQ(rec.wait(30s), 128 + SIGKILL);
  pub.stop();
  const auto recovered =
      run({bin("afford"), "bag", "recover", file, "-o", tmp.file("whole.mcap")}, 60s);
  ASSERT_EQ(recovered.exit_code, 0) << recovered.err << recovered.out;
  afford::mcap::Reader whole(tmp.file("whole.mcap"));
  ASSERT_TRUE(whole.summary().has_value());
  std::vector<uint32_t> sequences;
  whole.read_messages([&](const afford::mcap::Channel& c, const afford::mcap::Schema*,
                          const afford::mcap::Message& m) {
    EXPECT_EQ(c.topic, topic);
    sequences.push_back(m.sequence);
  });
  EXPECT_GE(sequences.size(), seen);
  for (size_t i = 0; i < sequences.size(); ++i)
    ASSERT_EQ(sequences[i], i) << "a gap before the end";
}

}  // namespace
