// Primitives as Foxglove's 3D panel draws them (foxglove.SceneUpdate in JSON): a plane as its
// hull's outline in its own frame, a cylinder with its radius and length, colours by affordance.
#include <afford/viewer/scenes.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace {

using Json = nlohmann::json;
namespace msg = afford::msg;

msg::Primitives two_primitives() {
  msg::Primitives f;
  f.header().frame_id("camera_optical");
  f.header().stamp().sec(1766300000);
  f.header().stamp().nanosec(5);
  msg::Primitive plane;
  plane.id(3);
  plane.type(msg::PRIMITIVE_PLANE);
  plane.gravity_relation(msg::GRAVITY_HORIZONTAL_UP);
  plane.pose().position().z(1.5);
  plane.pose().orientation().w(1);
  for (const auto& [x, y] : {std::pair{-0.6, -0.4}, {0.6, -0.4}, {0.6, 0.4}}) {
    msg::Point2 q;
    q.x(x);
    q.y(y);
    plane.hull().push_back(q);
  }
  msg::Primitive rail;
  rail.id(7);
  rail.type(msg::PRIMITIVE_CYLINDER);
  rail.radius(0.02);
  rail.length(1.1);
  rail.pose().orientation().w(1);
  f.primitives() = {plane, rail};
  return f;
}

TEST(Scenes, PrimitivesBecomeASceneUpdate) {
  const auto j = Json::parse(afford::viewer::scene_update_json(two_primitives()));
  ASSERT_EQ(j["deletions"].size(), 1u) << "the last frame's entities go first";
  ASSERT_EQ(j["entities"].size(), 2u);
  const auto& plane = j["entities"][0];
  EXPECT_EQ(plane["id"], "primitive-3");
  EXPECT_EQ(plane["frame_id"], "camera_optical");
  EXPECT_EQ(plane["timestamp"], (Json{{"sec", 1766300000}, {"nsec", 5}}));
  ASSERT_EQ(plane["lines"].size(), 1u);
  EXPECT_EQ(plane["lines"][0]["type"], 1) << "LINE_LOOP";
  ASSERT_EQ(plane["lines"][0]["points"].size(), 3u);
  EXPECT_EQ(plane["lines"][0]["points"][1], (Json{{"x", 0.6}, {"y", -0.4}, {"z", 0.0}}));
  EXPECT_EQ(plane["lines"][0]["pose"]["position"]["z"], 1.5);
  EXPECT_GT(plane["lines"][0]["color"]["g"].get<double>(), 0.5) << "support: green";
  const auto& rail = j["entities"][1];
  ASSERT_EQ(rail["cylinders"].size(), 1u);
  EXPECT_EQ(rail["cylinders"][0]["size"], (Json{{"x", 0.04}, {"y", 0.04}, {"z", 1.1}}));
  EXPECT_TRUE(rail["lines"].empty());
}

TEST(Scenes, TheSchemaNamesTheMembersWritten) {
  const auto& s = afford::viewer::scene_update_schema();
  EXPECT_EQ(s.name, "foxglove.SceneUpdate");
  const auto schema = Json::parse(s.text);
  const auto& entity = schema["properties"]["entities"]["items"]["properties"];
  const auto written = Json::parse(afford::viewer::scene_update_json(two_primitives()));
  for (const auto& [key, value] : written["entities"][0].items())
    EXPECT_TRUE(entity.contains(key)) << key;
}

}  // namespace

namespace {

TEST(Scenes, ReachableHypothesesBecomeArrowsOntoTheirBestPoses) {
  msg::AffordanceHypotheses f;
  f.header().frame_id("head_camera");
  f.stance_frame("stance");
  msg::AffordanceHypothesis reachable, not_reachable;
  reachable.id(4);
  reachable.affordance("support");
  reachable.end_effector("right_foot");
  reachable.reachable(true);
  msg::Pose X_SE;  // the TCP 0.2 m up, its z up: the sole presses down onto it
  X_SE.position().z(0.2);
  X_SE.orientation().w(1);
  reachable.best_poses({X_SE});
  not_reachable.id(5);
  not_reachable.best_poses({X_SE});
  f.hypotheses({reachable, not_reachable});
  const auto j = Json::parse(afford::viewer::scene_update_json(f));
  ASSERT_EQ(j["entities"].size(), 1u) << "only the reachable one";
  const auto& e = j["entities"][0];
  EXPECT_EQ(e["id"], "hypothesis-4");
  EXPECT_EQ(e["frame_id"], "stance");
  const auto& a = e["arrows"][0];
  // It starts above the TCP and points down (+90 deg about y: its x onto -z).
  EXPECT_NEAR(a["pose"]["position"]["z"].get<double>(), 0.2 + 0.15, 1e-12);
  EXPECT_NEAR(a["pose"]["orientation"]["y"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(a["pose"]["orientation"]["w"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(a["shaft_length"].get<double>() + a["head_length"].get<double>(), 0.15, 1e-12);
  EXPECT_GT(a["color"]["g"].get<double>(), 0.5) << "support: green";
  const auto schema = Json::parse(afford::viewer::scene_update_schema().text);
  for (const auto& [key, value] : e.items())
    EXPECT_TRUE(schema["properties"]["entities"]["items"]["properties"].contains(key)) << key;
}

}  // namespace
