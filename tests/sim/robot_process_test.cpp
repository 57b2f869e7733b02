// afford-sim-robot over DDS: its state with TCP poses, a Cartesian approach of the right hand, a
// joint trajectory, and a refused command reported in the state.
#include <condition_variable>
#include <mutex>

#include <gtest/gtest.h>

#include <afford/core/node.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/robot_traits.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;

struct States {
  std::mutex m;
  std::condition_variable cv;
  std::optional<afford::msg::RobotState> last;
  bool wait(const std::function<bool(const afford::msg::RobotState&)>& pred,
            std::chrono::milliseconds t) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, t, [&] { return last && pred(*last); });
  }
};

Eigen::Vector3d tcp(const afford::msg::RobotState& s, const std::string& name) {
  for (const auto& e : s.end_effectors())
    if (e.name() == name) return afford::msg::from_msg(e.X_WE()).translation();
  ADD_FAILURE() << "no " << name;
  return Eigen::Vector3d::Zero();
}

TEST(SimRobotProcess, CartesianApproachTrajectoryAndRefusals) {
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  States states;
  auto sub = node.subscribe<afford::msg::RobotState>(
      "afford/robot/state",
      [&](const afford::msg::RobotState& s) {
        std::lock_guard lock(states.m);
        states.last = s;
        states.cv.notify_all();
      },
      afford::Qos::sensor(10));
  auto cart = node.publish<afford::msg::CartesianVelocity>("afford/robot/cartesian_velocity",
                                                           afford::Qos::events());
  auto traj =
      node.publish<afford::msg::JointTrajectory>("afford/robot/trajectory", afford::Qos::events());
  Child robot({bin("afford-sim-robot"), "--set", "stance=[0.9, 0.0, 0.0]"});
  ASSERT_TRUE(states.wait([](const auto&) { return true; }, 30s)) << robot.stderr_text();
  ASSERT_TRUE(cart.wait_for_subscriptions(1, 30s));
  ASSERT_TRUE(traj.wait_for_subscriptions(1, 30s));
  Eigen::Vector3d p0;
  {
    std::lock_guard lock(states.m);
    EXPECT_EQ(states.last->joint_names().size(), 31u);
    EXPECT_NEAR(states.last->X_WS().position().x(), 0.9, 1e-12);
    p0 = tcp(*states.last, "right_hand");
    EXPECT_NEAR(tcp(*states.last, "left_foot").z(), 0.0, 1e-9);
  }
  // 2.5 cm towards the door (world +x), as the verification's approach.
  afford::msg::CartesianVelocity c;
  c.end_effector("right_hand");
  c.linear_mps().x(0.05);
  c.duration_s(0.5);
  cart.publish(c);
  ASSERT_TRUE(states.wait([](const auto& s) { return s.motion() == "cartesian"; }, 10s));
  ASSERT_TRUE(states.wait([](const auto& s) { return s.motion() == "idle"; }, 10s));
  {
    std::lock_guard lock(states.m);
    const Eigen::Vector3d d = tcp(*states.last, "right_hand") - p0;
    EXPECT_NEAR(d.x(), 0.025, 2e-3);
    EXPECT_NEAR(d.tail<2>().norm(), 0.0, 1e-3);
  }
  // A trajectory of one joint; the others hold.
  afford::msg::JointTrajectory t;
  t.joint_names({"r_elbow"});
  afford::msg::JointTrajectoryPoint pt;
  pt.positions({-0.9});
  pt.time_from_start_s(0.5);
  t.points({pt});
  traj.publish(t);
  const auto at = [](const afford::msg::RobotState& s, const std::string& j) {
    for (size_t k = 0; k < s.joint_names().size(); ++k)
      if (s.joint_names()[k] == j) return s.positions()[k];
    return std::nan("");
  };
  ASSERT_TRUE(states.wait(
      [&](const auto& s) {
        return s.motion() == "idle" && std::abs(at(s, "r_elbow") + 0.9) < 1e-6;
      },
      20s))
      << robot.stderr_text();
  // Refused: a joint the robot does not have.
  t.joint_names({"tail"});
  traj.publish(t);
  ASSERT_TRUE(states.wait(
      [](const auto& s) { return s.last_error().find("no joint 'tail'") != std::string::npos; },
      10s));
  EXPECT_EQ(robot.stop(), 0);
}

}  // namespace
