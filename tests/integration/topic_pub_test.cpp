// Issue 24: `afford topic pub` of any project type from YAML or JSON, read back by `afford topic
// echo`: every field of a Primitives message round-trips; bad data names the member at fault.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using afford::testing::bin;
using afford::testing::Child;
using afford::testing::run;
using namespace std::chrono_literals;

// Every member of Primitives (and of Primitive, Header, Pose, ...) set away from its default.
const char* const kPrimitives = R"({
  "header": {"stamp": {"sec": 1766300000, "nanosec": 123456789}, "frame_id": "camera_optical",
             "seq": 42},
  "up": {"x": 0.0, "y": -0.8660254, "z": -0.5},
  "input_points": 307200, "valid_points": 280001, "processing_ms": 31.25,
  "primitives": [
    {"id": 3, "type": "PRIMITIVE_PLANE",
     "pose": {"position": {"x": 0.1, "y": -0.2, "z": 1.5},
              "orientation": {"x": 0.0, "y": 0.7071068, "z": 0.0, "w": 0.7071068}},
     "coefficients": [0.0, -0.8660254, -0.5, 1.25],
     "extent": {"x": 1.2, "y": 0.8, "z": 0.0},
     "hull": [{"x": -0.6, "y": -0.4}, {"x": 0.6, "y": -0.4}, {"x": 0.6, "y": 0.4}],
     "area": 0.96, "radius": 0.0, "length": 0.0, "inlier_count": 51234, "rms_error": 0.004,
     "gravity_relation": "GRAVITY_HORIZONTAL_UP", "angle_to_up_deg": 2.5},
    {"id": 7, "type": "PRIMITIVE_CYLINDER",
     "pose": {"position": {"x": -0.3, "y": 0.1, "z": 2.0},
              "orientation": {"x": 0.5, "y": 0.5, "z": 0.5, "w": 0.5}},
     "coefficients": [-0.3, 0.1, 2.0, 0.0, 0.0, 1.0, 0.02],
     "extent": {"x": 0.04, "y": 0.04, "z": 1.1}, "hull": [],
     "area": 0.138, "radius": 0.02, "length": 1.1, "inlier_count": 812, "rms_error": 0.0015,
     "gravity_relation": "GRAVITY_INCLINED", "angle_to_up_deg": 38.0}],
  "has_robot_pose": true,
  "X_WS": {"position": {"x": 0.9, "y": 0.0, "z": 0.0},
           "orientation": {"x": 0.0, "y": 0.0, "z": 0.3826834, "w": 0.9238795}},
  "X_SC": {"position": {"x": 0.05, "y": 0.0, "z": 1.6},
           "orientation": {"x": -0.5, "y": 0.5, "z": -0.5, "w": 0.5}}
})";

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
