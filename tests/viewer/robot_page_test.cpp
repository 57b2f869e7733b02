// What the page needs to draw the robot (/robot.json): the URDF as served, each end effector's link
// and TCP offset, and the foot it stands on.
#include <afford/viewer/robot_page.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <afford/core/files.hpp>

namespace {

TEST(RobotPage, TheBundledRobotWithItsEndEffectorsAndTheLeftFootToStandOn) {
  const auto robot = afford::robot::Robot::load(afford::robot::bundled_robot_path());
  const auto urdf =
      afford::files::read_input(robot.description.urdf_path, afford::files::kMaxUrdfBytes, "URDF");
  const auto j = nlohmann::json::parse(afford::viewer::robot_page_json(robot, urdf));
  EXPECT_EQ(j["name"], "armar4_like");
  EXPECT_EQ(j["urdf"], urdf);
  EXPECT_EQ(j["anchor"], "left_foot");
  ASSERT_EQ(j["end_effectors"].size(), robot.description.end_effectors.size());
  for (const auto& e : robot.description.end_effectors) {
    const auto& got = j["end_effectors"][e.name];
    EXPECT_EQ(got["link"], robot.model.links().at(static_cast<std::size_t>(e.link)).name) << e.name;
    EXPECT_NEAR(got["X_LE"]["position"]["x"].get<double>(), e.X_LE.translation().x(), 1e-12);
    EXPECT_NEAR(got["X_LE"]["position"]["z"].get<double>(), e.X_LE.translation().z(), 1e-12);
    const double w = got["X_LE"]["orientation"]["w"], x = got["X_LE"]["orientation"]["x"],
                 y = got["X_LE"]["orientation"]["y"], z = got["X_LE"]["orientation"]["z"];
    EXPECT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-12) << e.name;
  }
  EXPECT_EQ(j["end_effectors"]["left_foot"]["link"], "l_sole");
}

}  // namespace
