// afford-sim-robot + afford-sim-contact over DDS: the right hand driven 5 cm into a wall 3 cm in
// front of it; the wrench at the sensor grows to the contact's force, pointing back out of the
// wall.
#include <condition_variable>
#include <mutex>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <afford/core/node.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/robot_traits.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;

TEST(SimContactProcess, HandPushedIntoAWallFeelsIt) {
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  std::mutex m;
  std::condition_variable cv;
  std::optional<afford::msg::RobotState> state;
  std::optional<afford::msg::WrenchStamped> wrench;
  double peak = 0;
  auto ssub = node.subscribe<afford::msg::RobotState>(
      "afford/robot/state",
      [&](const afford::msg::RobotState& s) {
        std::lock_guard lock(m);
        state = s;
        cv.notify_all();
      },
      afford::Qos::sensor(10));
  auto wsub = node.subscribe<afford::msg::WrenchStamped>(
      "afford/sim/ft/applied_wrench",
      [&](const afford::msg::WrenchStamped& w) {
        std::lock_guard lock(m);
        wrench = w;
        peak = std::max(peak, afford::msg::from_msg(w.wrench().force()).norm());
        cv.notify_all();
      },
      afford::Qos::sensor(10));
  auto cart = node.publish<afford::msg::CartesianVelocity>("afford/robot/cartesian_velocity",
                                                           afford::Qos::events());
  Child robot({bin("afford-sim-robot")});
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, 30s, [&] { return state.has_value(); })) << robot.stderr_text();
    for (const auto& e : state->end_effectors())
      if (e.name() == "right_hand") X_WE = afford::msg::from_msg(e.X_WE());
  }
  const Eigen::Vector3d p = X_WE.translation();
  // A wall whose face is 3 cm in front of the hand (world +x), probe radius 1 cm.
  const auto scene = afford::testing::write_temp_file(
      fmt::format("name: wall\nobjects:\n  - {{name: wall, shape: box, size: [0.1, 2.0, 2.0], "
                  "position: [{}, {}, {}]}}\n",
                  p.x() + 0.03 + 0.05, p.y(), p.z()),
      ".yaml");
  Child contact({bin("afford-sim-contact"), "--set", "scene=" + scene});
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, 30s, [&] { return wrench.has_value(); }))
        << contact.stderr_text();
    EXPECT_EQ(afford::msg::from_msg(wrench->wrench().force()).norm(), 0.0) << "not touching yet";
  }
  ASSERT_TRUE(cart.wait_for_subscriptions(1, 30s));
  afford::msg::CartesianVelocity c;
  c.end_effector("right_hand");
  c.linear_mps().x(0.05);
  c.duration_s(
      0.42);  // 2.1 cm: 1.1 cm into the 1 cm probe's reach of the wall -> 20 kN/m x 1 mm = 20 N
  cart.publish(c);
  std::unique_lock lock(m);
  ASSERT_TRUE(
      cv.wait_for(lock, 20s, [&] { return state && state->motion() == "idle" && peak > 10; }))
      << contact.stderr_text() << robot.stderr_text();
  cv.wait_for(lock, 500ms);  // the last states after the motion ended
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (const auto& e : state->end_effectors())
    if (e.name() == "right_hand") X = afford::msg::from_msg(e.X_WE());
  const double penetration = X.translation().x() - (p.x() + 0.03 - 0.01);
  const Eigen::Vector3d f_W = X.linear() * afford::msg::from_msg(wrench->wrench().force());
  EXPECT_NEAR(f_W.x(), -20000.0 * penetration, 0.5) << "penetration " << penetration;
  EXPECT_GT(-f_W.x(), 10.0);
  EXPECT_LT(f_W.tail<2>().norm(), 1e-6 + 0.01 * f_W.norm());
}

}  // namespace
