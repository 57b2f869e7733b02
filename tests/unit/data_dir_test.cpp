// afford::data_dir(): a build finds the shipped data in its source tree, AFFORD_DATA_DIR wins
// (installed executables find <prefix>/share/afford: install_package_test).
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include <afford/core/data_dir.hpp>

namespace {

TEST(DataDir, TheBuildFindsTheSourceTreeAndTheEnvironmentWins) {
  ::unsetenv("AFFORD_DATA_DIR");
  const std::string robot =
      afford::data_file("components/robot/models/armar4_like/armar4_like.yaml");
  EXPECT_TRUE(std::filesystem::is_regular_file(robot)) << robot;
  EXPECT_TRUE(std::filesystem::is_regular_file(afford::data_file("scenarios/staircase.yaml")));
  ::setenv("AFFORD_DATA_DIR", "/opt/robot-data", 1);
  EXPECT_EQ(afford::data_dir(), "/opt/robot-data");
  EXPECT_EQ(afford::data_file("scenarios/table.yaml"), "/opt/robot-data/scenarios/table.yaml");
  ::unsetenv("AFFORD_DATA_DIR");
  EXPECT_EQ(afford::data_file("x"), robot.substr(0, robot.find("components/")) + "x");
}

}  // namespace
