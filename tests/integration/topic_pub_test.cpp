// Issue 24: `afford topic pub` of any project type from YAML or JSON, read back by `afford topic
// echo`: every field of a Primitives message round-trips; bad data names the member at fault.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sample_messages.hpp"
#include "test_support.hpp"

namespace {

using afford::testing::bin;
using afford::testing::Child;
using afford::testing::kPrimitives;
using afford::testing::run;
using namespace std::chrono_literals;

TEST(TopicPub, IntoTopicEchoRoundTripsEveryFieldOfPrimitives) {
  const auto sent = nlohmann::json::parse(kPrimitives);
  // The echo waits for the publisher (whose last sample it gets: transient local).
  Child echo(
      {bin("afford"), "topic", "echo", "test/pub/primitives", "-n", "1", "--json", "--wait", "60"});
  const auto pub = run({bin("afford"), "topic", "pub", "test/pub/primitives",
                        "afford::msg::Primitives", kPrimitives, "--wait", "30"},
                       60s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  EXPECT_NE(pub.out.find("published 1 afford::msg::Primitives on test/pub/primitives"),
            std::string::npos)
      << pub.out;
  ASSERT_EQ(echo.wait(60s), 0) << echo.stderr_text();
  const auto got = nlohmann::json::parse(echo.stdout_text());
  EXPECT_EQ(got, sent) << "sent:\n" << sent.dump(2) << "\ngot:\n" << got.dump(2);
}

TEST(TopicPub, YamlShortTypeNamesAndDefaults) {
  Child echo(
      {bin("afford"), "topic", "echo", "test/pub/pose", "-n", "1", "--json", "--wait", "60"});
  const auto pub = run({bin("afford"), "topic", "pub", "test/pub/pose", "afford/msg/PoseStamped",
                        "{child_frame_id: hand, pose: {position: {z: 1.25}}}", "--wait", "30"},
                       60s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_EQ(echo.wait(60s), 0) << echo.stderr_text();
  const auto got = nlohmann::json::parse(echo.stdout_text());
  EXPECT_EQ(got["child_frame_id"], "hand");
  EXPECT_EQ(got["pose"]["position"]["z"], 1.25);
  EXPECT_EQ(got["pose"]["position"]["x"], 0.0) << "left out: the default";
}

// Bad data is a usage error naming the member's path, before anything is published.
TEST(TopicPub, BadDataNamesTheMember) {
  const auto expect_refused = [](const std::string& type, const std::string& data,
                                 const std::string& message) {
    const auto r = run({bin("afford"), "topic", "pub", "test/pub/bad", type, data}, 30s);
    EXPECT_EQ(r.exit_code, 64) << data << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << data << ": " << r.err;
  };
  expect_refused("Primitives", "{primitives: [{id: 1}, {tyep: PRIMITIVE_PLANE}]}",
                 "primitives[1].tyep: afford::msg::Primitive has no such member");
  expect_refused("Primitives", "{primitives: [{type: PLANE}]}",
                 "primitives[0].type: 'PLANE' is none of PRIMITIVE_PLANE, PRIMITIVE_CYLINDER");
  expect_refused("Primitives", "{input_points: -1}",
                 "input_points: -1 is out of the member's range [0, 4294967295]");
  expect_refused("Primitives", "{up: {x: fast}}", "up.x: expected a number, got \"fast\"");
  expect_refused("Primitives", "{up: [1, 2", "not YAML: line 1");
  expect_refused("NoSuchType", "{}", "'NoSuchType' names none (or several) of the project's types");
}

}  // namespace
