// Issue 20, "independent reader": a file afford_mcap writes is read by the ecosystem's own MCAP
// library (npm @mcap/core, the one Foxglove uses), through its index and linearly with its CRC
// checks, and holds what was written: the same topics and counts, schemas, chunk indexes, and the
// same bytes in every message (an FNV-1a hash over them in log-time order).
#include <chrono>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <afford/core/random.hpp>
#include <afford/mcap/mcap.hpp>

#include "test_support.hpp"

namespace {

namespace mcap = afford::mcap;
namespace fs = std::filesystem;

uint32_t fnv1a(uint32_t h, const void* data, size_t n) {
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<const uint8_t*>(data)[i]) * 16777619u;
  return h;
}

TEST(McapNode, TheEcosystemsReaderReadsWhatWasWritten) {
  const std::string web = AFFORD_VIEWER_WEB;
  if (!fs::exists(web + "/node_modules/@mcap/core") ||
      afford::testing::run({"node", "--version"}, std::chrono::seconds(10)).exit_code != 0)
    GTEST_SKIP() << "no node or no " << web << "/node_modules (scripts/install-deps.sh: npm ci)";
  const afford::testing::TempDir tmp("mcap_node");
  const fs::path& dir = tmp.path();
  const std::string file = (dir / "a.mcap").string();
  std::map<std::string, int> counts;
  uint32_t hash = 2166136261u;
  uint32_t chunks = 0;
  {
    mcap::WriterOptions opt;
    opt.chunk_bytes = 32 << 10;
    mcap::Writer w(file, opt);
    const uint16_t s = w.add_schema("afford::msg::Wrench", "omgidl", "module afford { };");
    const uint16_t c[2] = {
        w.add_channel(s, "afford/ft/wrench", "cdr", {{"durability", "volatile"}}),
        w.add_channel(0, "afford/log", "json")};
    afford::SplitMix64 rng(7);
    for (uint32_t i = 0; i < 500; ++i) {
      mcap::Message m;
      m.channel_id = c[i % 2 == 0 || i % 5 == 0 ? 0 : 1];
      m.sequence = i;
      m.log_time_ns = 5'000'000'000ull + 1'000'000ull * i;
      m.publish_time_ns = m.log_time_ns - 100;
      m.data.resize(1 + rng.below(3000));
      for (auto& ch : m.data) ch = static_cast<char>('a' + rng.below(8));  // compressible
      w.write(m);
      ++counts[m.channel_id == c[0] ? "afford/ft/wrench" : "afford/log"];
      hash = fnv1a(fnv1a(hash, &m.sequence, 4), m.data.data(), m.data.size());
    }
    w.close();
    chunks = w.statistics().chunk_count;
  }
  const auto node = afford::testing::run(
      {"node", std::string(AFFORD_TESTS_DIR) + "/recorder/mcap_read.mjs", file},
      std::chrono::seconds(60), {{"AFFORD_VIEWER_WEB", web}});
  ASSERT_EQ(node.exit_code, 0) << "node could not read the file: " << node.err;
  std::istringstream lines(node.out);
  int ways = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << node.out;
    ++ways;
    const std::string way = j["way"];
    EXPECT_EQ(j["counts"]["afford/ft/wrench"].get<int>(), counts["afford/ft/wrench"]) << way;
    EXPECT_EQ(j["counts"]["afford/log"].get<int>(), counts["afford/log"]) << way;
    EXPECT_EQ(j["schemas"], nlohmann::json::array({"afford::msg::Wrench|omgidl"})) << way;
    EXPECT_EQ(j["hash"].get<uint32_t>(), hash) << way << ": the messages' bytes differ";
    if (way == "indexed") {
      EXPECT_EQ(j["messageCount"].get<int>(), 500);
      EXPECT_EQ(j["chunkCount"].get<uint32_t>(), chunks);
      EXPECT_EQ(j["chunkIndexes"].get<uint32_t>(), chunks);
      EXPECT_GT(chunks, 3u);
    } else {
      EXPECT_TRUE(j["footer"].get<bool>());
      EXPECT_TRUE(j["done"].get<bool>());
    }
  }
  EXPECT_EQ(ways, 2) << node.out;
}

}  // namespace
