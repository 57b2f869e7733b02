// afford-affordances as a process: camera -> perception -> affordances over DDS, and a bad rules
// file refused at start.
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <optional>

#include <gtest/gtest.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/stance.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;

const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";

TEST(AffordancesProcess, BadRulesFileIsRefusedAtStart) {
  const std::string f = afford::testing::write_temp_file(
      "rules:\n  - {affordance: support, surface: planar, area_m2: [2, 1], end_effectors: [hand], "
      "eef_axis: z, along: normal}\n",
      ".yaml");
  Child p({bin("afford-affordances"), "--set", "rules=" + f});
  EXPECT_EQ(p.wait(20s), afford::kExitConfig);
  EXPECT_NE(p.stderr_text().find(f + ":2"), std::string::npos) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("empty (min > max)"), std::string::npos) << p.stderr_text();
}

// camera -> perception -> affordances on the table scene; on_robot: the camera rides on the
// simulated robot's head (mount), X_SC from the robot's state at each cloud's stamp, else fixed in
// the scene with its pose in the stance frame given to afford-affordances.
void table_top_is_found(bool on_robot) {
  // A right-hand stability map (coarse, ~2 s).
  const auto robot = afford::robot::Robot::load(kRobot);
  const std::string file = afford::reachability::generate_maps(
      robot, {afford::reachability::coarse_options("right_hand")},
      "/tmp/afford-aff-process-" + std::to_string(::getpid()) + "-")[0];

  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  std::mutex m;
  std::condition_variable cv;
  std::vector<afford::msg::AffordanceHypotheses> got;
  auto sub = node.subscribe<afford::msg::AffordanceHypotheses>(
      "afford/affordances/hypotheses",
      [&](const afford::msg::AffordanceHypotheses& h) {
        std::lock_guard lock(m);
        got.push_back(h);
        cv.notify_all();
      },
      afford::Qos::events(50));
  // The robot at (0.55, 0) facing +x, its head turned right and down onto the table: the scene's
  // robot_head camera, or the robot's head_camera link at that posture.
  const std::string scene = "scene=" + std::string(AFFORD_SCENES_DIR) + "/table.yaml";
  std::vector<std::string> camera_args{
      bin("afford-sim-camera"), "--set", scene, "--set", "rate_hz=4", "--set", "camera=robot_head"};
  if (on_robot) camera_args.back() = "mount=head_camera";
  std::optional<Child> sim_robot;
  if (on_robot)
    sim_robot.emplace(std::vector<std::string>{bin("afford-sim-robot"), "--set",
                                               "stance=[0.55, 0, 0]", "--set",
                                               "posture=[neck_yaw=-0.42, neck_pitch=0.68]"});
  Child affordances({bin("afford-affordances"), "--set", "maps=[" + file + "]", "--set",
                     "camera_position_m=[0.05, 0, 1.55]", "--set",
                     "camera_look_at_m=[0.95, -0.4, 0.75]"});
  Child perception({bin("afford-perception")});
  Child camera(camera_args);
  std::unique_lock lock(m);
  ASSERT_TRUE(cv.wait_for(lock, 40s, [&] { return got.size() >= 2; }))
      << affordances.stderr_text() << perception.stderr_text() << camera.stderr_text();
  const auto& h = got.back();
  EXPECT_EQ(h.header().frame_id(), on_robot ? "head_camera" : "camera_optical");
  EXPECT_EQ(h.stance_frame(), "stance");
  if (on_robot) {  // X_SC is the head camera's at the robot's posture, not the fixed one
    afford::robot::RobotData data(robot.model);
    Eigen::VectorXd q = robot.description.rest_posture;
    q[robot.model.joint_index("neck_yaw")] = -0.42;
    q[robot.model.joint_index("neck_pitch")] = 0.68;
    afford::robot::forward_kinematics(robot.model, data, q, afford::robot::stance_root(robot));
    const auto X_SC =
        afford::robot::frame_pose(robot.model, data, robot.model.link_index("head_camera"));
    EXPECT_TRUE(afford::msg::from_msg(h.X_SC()).isApprox(X_SC, 1e-6));
  }
  EXPECT_GT(h.hypotheses().size(), 10u);
  bool table_top = false;
  for (const auto& x : h.hypotheses()) {
    // The table top: support by the right hand, reachable, with poses near 0.76 m and a TSR on it.
    if (x.affordance() == "support" && x.end_effector() == "right_hand" && x.reachable()) {
      table_top |= std::abs(x.tsr().X_SW().position().z() - 0.76) < 0.03 && !x.best_poses().empty();
    }
  }
  EXPECT_TRUE(table_top);
  EXPECT_GE(h.reachable_count(), 2u);
}

TEST(AffordancesProcess, CameraToPerceptionToHypotheses) {
  table_top_is_found(false);
}

// Issue 18, point 1: the camera on the robot's head, its pose from the robot's kinematics.
TEST(AffordancesProcess, CameraOnTheRobotsHeadToHypotheses) {
  table_top_is_found(true);
}

}  // namespace
