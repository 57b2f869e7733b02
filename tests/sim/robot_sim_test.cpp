// The simulated robot: joint trajectories within speed and position limits, Cartesian TCP motion
// with the orientation held and only the arm moving, bad commands refused.
#include <gtest/gtest.h>

#include <afford/sim/robot_sim.hpp>

#include "test_support.hpp"

namespace {

namespace sim = afford::sim;
namespace rb = afford::robot;

const rb::Robot& robot() {
  static const rb::Robot r =
      rb::Robot::load(std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml");
  return r;
}

Eigen::Isometry3d stance() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.9, 0.0, 0.0);
  return X;
}

TEST(RobotSim, TrajectoryWithinTheSpeedLimits) {
  const auto& r = robot();
  sim::RobotSim s(r, stance(), 0.5);
  const int j = r.description.groups.at("right_arm").front();  // r_shoulder_pitch
  Eigen::VectorXd goal = s.q();
  goal[j] = std::clamp(goal[j] - 1.0, r.model.limits()[j].lower, r.model.limits()[j].upper);
  const double dq = std::abs(goal[j] - s.q()[j]);
  s.follow({{goal, 0.1}});  // asked for in 0.1 s: the speed limit makes it slower
  double t = 0;
  const double v_max = 0.5 * r.model.limits()[j].velocity;
  while (s.motion() == sim::RobotSim::Motion::trajectory && t < 30) {
    s.step(0.01);
    t += 0.01;
    EXPECT_LE(std::abs(s.qd()[j]), v_max + 1e-9);
  }
  EXPECT_EQ(s.motion(), sim::RobotSim::Motion::idle);
  EXPECT_NEAR(s.q()[j], goal[j], 1e-9);
  EXPECT_GE(t, dq / v_max - 0.011);
  EXPECT_LE(t, dq / v_max + 0.05);
}

TEST(RobotSim, CartesianMotionMovesOnlyTheArm) {
  const auto& r = robot();
  sim::RobotSim s(r, stance());
  const auto X0 = s.X_WE("right_hand");
  const auto q0 = s.q();
  const auto& arm = r.description.groups.at("right_arm");
  // 5 cm forward in 1 s, as the verification's approach does.
  s.move_cartesian("right_hand", Eigen::Vector3d(0.05, 0, 0), 1.0, arm);
  for (int i = 0; i < 100; ++i) s.step(0.01);
  EXPECT_EQ(s.motion(), sim::RobotSim::Motion::idle);
  const auto X1 = s.X_WE("right_hand");
  EXPECT_NEAR((X1.translation() - X0.translation() - Eigen::Vector3d(0.05, 0, 0)).norm(), 0.0,
              1e-3);
  EXPECT_LT(Eigen::AngleAxisd(X1.linear() * X0.linear().transpose()).angle(), 1e-3);
  for (int j = 0; j < r.model.dof(); ++j) {
    if (std::find(arm.begin(), arm.end(), j) != arm.end()) continue;
    EXPECT_EQ(s.q()[j], q0[j]) << r.model.joint_names()[j] << " moved";
  }
  // The feet stay where the stance puts them.
  const auto X_WL = s.X_WE("left_foot");
  EXPECT_NEAR(X_WL.translation().z(), 0.0, 1e-9);
  EXPECT_NEAR(s.X_WE("right_foot").translation().z(), 0.0, 1e-6);
}

TEST(RobotSim, BadCommandsAreRefused) {
  const auto& r = robot();
  sim::RobotSim s(r, stance());
  using afford::testing::expect_throw_with;
  expect_throw_with<std::invalid_argument>(
      [&] {
        s.follow({{Eigen::VectorXd::Zero(3), 1.0}});
      },
      {"point 0", "31"});
  Eigen::VectorXd q = s.q();
  q[0] = 100;
  expect_throw_with<std::invalid_argument>([&] { s.follow({{q, 1.0}}); }, {"outside"});
  q = s.q();
  expect_throw_with<std::invalid_argument>(
      [&] {
        s.follow({{q, 1.0}, {q, 0.5}});
      },
      {"point 1", "increase"});
  q[3] = std::nan("");
  EXPECT_THROW(s.follow({{q, 1.0}}), std::invalid_argument);
  EXPECT_THROW(s.move_cartesian("tentacle", Eigen::Vector3d::Zero(), 1.0, {1}), rb::ModelError);
  EXPECT_THROW(s.move_cartesian("right_hand", Eigen::Vector3d(std::nan(""), 0, 0), 1.0, {1}),
               std::invalid_argument);
  EXPECT_THROW(s.move_cartesian("right_hand", Eigen::Vector3d::Zero(), 1.0, {}),
               std::invalid_argument);
  EXPECT_EQ(s.motion(), sim::RobotSim::Motion::idle) << "a refused command changes nothing";
}

}  // namespace
