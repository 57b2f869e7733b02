// Issue 20: `afford bag info` and `afford bag recover` on recordings afford_mcap wrote: the topics,
// types and counts from the index; a file cut short (as by SIGKILL) scanned up to where it stops,
// exit 78 with the offset and what to run; recovered whole, with its index; a file that is no
// MCAP at all refused with exit 78.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <afford/mcap/mcap.hpp>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace mcap = afford::mcap;

struct CliRun {
  int rc = -1;
  std::string out;  // stdout, then stderr unless stdout_only
};

// Runs `afford ARGS...` (bounded).
CliRun afford_cli(std::vector<std::string> args, bool stdout_only = false) {
  args.insert(args.begin(), afford::testing::bin("afford"));
  const auto r = afford::testing::run(args, std::chrono::seconds(60));
  return {r.exit_code, stdout_only ? r.out : r.out + r.err};
}

TEST(BagCli, InfoAndRecover) {
  const afford::testing::TempDir tmp("bag_cli");
  const fs::path& dir = tmp.path();
  const std::string file = (dir / "run.mcap").string();
  {
    mcap::WriterOptions opt;
    opt.chunk_bytes = 16 << 10;
    mcap::Writer w(file, opt);
    const auto s = w.add_schema("afford::msg::Wrench", "omgidl", "module afford {};");
    const auto wrench = w.add_channel(s, "afford/ft/wrench", "cdr", {{"reliability", "reliable"}});
    const auto log = w.add_channel(0, "afford/log", "json");
    for (uint32_t i = 0; i < 1000; ++i) {
      // 1 kHz wrench for 1 s, and a log line every 100 ms.
      w.write({wrench, i, 1'000'000'000ull + 1'000'000ull * i, 0, std::string(64, 'w')});
      if (i % 100 == 0) w.write({log, i, 1'000'000'000ull + 1'000'000ull * i, 0, "{}"});
    }
  }
  const CliRun info = afford_cli({"bag", "info", "--json", file});
  ASSERT_EQ(info.rc, 0) << info.out;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_TRUE(j["indexed"].get<bool>());
  EXPECT_EQ(j["messages"].get<int>(), 1010);
  ASSERT_EQ(j["channels"].size(), 2u);
  EXPECT_EQ(j["channels"][0]["topic"], "afford/ft/wrench");
  EXPECT_EQ(j["channels"][0]["type"], "afford::msg::Wrench");
  EXPECT_EQ(j["channels"][0]["messages"].get<int>(), 1000);
  EXPECT_NEAR(j["channels"][0]["rate_hz"].get<double>(), 1000.0, 2.0);
  EXPECT_EQ(j["channels"][0]["metadata"]["reliability"], "reliable");
  EXPECT_NEAR(j["duration_s"].get<double>(), 0.999, 1e-9);

  // Cut at two thirds: scanned, exit 78, the offset and the remedy named.
  std::ifstream in(file, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const std::string cut = (dir / "cut.mcap").string();
  std::ofstream(cut, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 2 / 3));
  const CliRun cut_info = afford_cli({"bag", "info", cut});
  EXPECT_EQ(cut_info.rc, 78) << cut_info.out;
  EXPECT_NE(cut_info.out.find("no index: scanned"), std::string::npos) << cut_info.out;
  EXPECT_NE(cut_info.out.find("offset"), std::string::npos) << cut_info.out;
  EXPECT_NE(cut_info.out.find("afford bag recover"), std::string::npos) << cut_info.out;

  const CliRun scanned = afford_cli({"bag", "info", "--json", cut}, /*stdout_only=*/true);
  const int read_before_cut = nlohmann::json::parse(scanned.out)["messages"].get<int>();
  const CliRun rec = afford_cli({"bag", "recover", cut});
  EXPECT_EQ(rec.rc, 0) << rec.out;
  const CliRun fixed = afford_cli({"bag", "info", "--json", (dir / "cut.recovered.mcap").string()});
  ASSERT_EQ(fixed.rc, 0) << fixed.out;
  const auto f = nlohmann::json::parse(fixed.out);
  EXPECT_TRUE(f["indexed"].get<bool>());
  // Every message of the complete chunks before the cut, and some were lost after it.
  EXPECT_EQ(f["messages"].get<int>(), read_before_cut) << fixed.out;
  EXPECT_GT(read_before_cut, 0);
  EXPECT_LT(read_before_cut, 1010);
  EXPECT_EQ(f["channels"][0]["type"], "afford::msg::Wrench");

  std::ofstream(dir / "text.mcap") << "not a recording\n";
  const CliRun text = afford_cli({"bag", "info", (dir / "text.mcap").string()});
  EXPECT_EQ(text.rc, 78) << text.out;
  EXPECT_NE(text.out.find("not an MCAP file"), std::string::npos) << text.out;
  // afford play refuses them before it starts DDS.
  const CliRun play_text = afford_cli({"play", (dir / "text.mcap").string()});
  EXPECT_EQ(play_text.rc, 78) << play_text.out;
  EXPECT_NE(play_text.out.find("not an MCAP file"), std::string::npos) << play_text.out;
  const CliRun bad_remap = afford_cli({"play", file, "--remap", "a=b"});
  EXPECT_EQ(bad_remap.rc, 64) << bad_remap.out;
  EXPECT_NE(bad_remap.out.find("FROM:=TO"), std::string::npos) << bad_remap.out;
}

}  // namespace
