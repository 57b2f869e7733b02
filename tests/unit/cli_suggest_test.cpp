// Issue 24: a mistyped subcommand gets the nearest ones; --version and --help say what a new user
// looks for (the components, where the docs are).
#include <gtest/gtest.h>

#include "suggest.hpp"
#include "test_support.hpp"

namespace {

using afford::cli::edit_distance;
using afford::cli::nearest;
using afford::testing::bin;
using afford::testing::run;
using namespace std::chrono_literals;

TEST(Suggest, EditDistance) {
  EXPECT_EQ(edit_distance("list", "list"), 0u);
  EXPECT_EQ(edit_distance("lst", "list"), 1u);
  EXPECT_EQ(edit_distance("topc", "topic"), 1u);
  EXPECT_EQ(edit_distance("", "echo"), 4u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST(Suggest, NearestFirstThenPrefixes) {
  const std::vector<std::string> top{"topic", "component", "robot", "reachability", "scenario"};
  EXPECT_EQ(nearest("topc", top), std::vector<std::string>{"topic"});
  EXPECT_EQ(nearest("reach", top), std::vector<std::string>{"reachability"}) << "a prefix";
  EXPECT_EQ(nearest("robto", top), std::vector<std::string>{"robot"});
  EXPECT_TRUE(nearest("xyzzy", top).empty());
  // Two-letter names are not all within reach of any two letters.
  EXPECT_TRUE(nearest("ab", {"ik", "hz"}).empty());
}

TEST(Cli, AMistypedSubcommandSuggestsTheNearest) {
  auto r = run({bin("afford"), "topic", "lst"}, 30s);
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_NE(r.err.find("did you mean 'afford topic list'?"), std::string::npos) << r.err;
  r = run({bin("afford"), "scenaro", "status", "x.yaml"}, 30s);
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_NE(r.err.find("did you mean 'afford scenario'?"), std::string::npos) << r.err;
}

TEST(Cli, VersionAndHelpNameTheComponentsAndTheDocs) {
  auto r = run({bin("afford"), "--version"}, 30s);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("afford ", 0), 0u) << r.out;
  r = run({bin("afford"), "--help"}, 30s);
  EXPECT_EQ(r.exit_code, 0);
  for (const char* part : {"afford-perception", "afford-verify", "afford-sim-camera", "Docs:"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " in\n" << r.out;
}

}  // namespace
