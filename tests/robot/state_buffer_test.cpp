// StateBuffer (issue 18, point 1): the robot state at a sensor sample's stamp, interpolated
// between the states around it; refused with a reason outside the buffer or across a stall.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <afford/robot/state_buffer.hpp>

namespace {

using afford::robot::StateBuffer;
using afford::robot::StateBufferOptions;
using afford::robot::TimedState;
constexpr int64_t kMs = 1'000'000;

TimedState state(int64_t t_ns, double yaw_rad, double x_m, double q0) {
  TimedState s;
  s.t_ns = t_ns;
  s.X_WS.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.X_WS.translation() = Eigen::Vector3d(x_m, 0, 0);
  s.q = Eigen::Vector2d(q0, -q0);
  return s;
}

TEST(StateBuffer, InterpolatesBetweenTheStatesAroundAStamp) {
  StateBuffer b;
  b.add(state(0, 0.0, 0.0, 0.0));
  b.add(state(100 * kMs, std::numbers::pi / 2, 1.0, 1.0));
  const auto s = b.at(25 * kMs);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->q[0], 0.25, 1e-12);
  EXPECT_NEAR(s->q[1], -0.25, 1e-12);
  EXPECT_NEAR(s->X_WS.translation().x(), 0.25, 1e-12);
  // Slerp: a quarter of the way from 0 to 90 degrees about z.
  EXPECT_NEAR(Eigen::AngleAxisd(s->X_WS.linear()).angle(), std::numbers::pi / 8, 1e-9);
  EXPECT_EQ(s->t_ns, 25 * kMs);
  const auto exact = b.at(100 * kMs);
  ASSERT_TRUE(exact);
  EXPECT_DOUBLE_EQ(exact->q[0], 1.0);
}

TEST(StateBuffer, RefusesStampsOutsideItOrAcrossAStall) {
  StateBufferOptions o;
  o.max_gap_ns = 50 * kMs;
  o.max_extrapolation_ns = 5 * kMs;
  StateBuffer b(o);
  std::string why;
  EXPECT_FALSE(b.at(0, &why));
  EXPECT_EQ(why, "no robot state yet");
  b.add(state(100 * kMs, 0, 0, 0));
  b.add(state(120 * kMs, 0, 0, 1));
  b.add(state(300 * kMs, 0, 0, 2));  // the stream stalled for 180 ms
  EXPECT_FALSE(b.at(90 * kMs, &why));
  EXPECT_NE(why.find("10.0 ms older than the oldest"), std::string::npos) << why;
  EXPECT_FALSE(b.at(306 * kMs, &why));
  EXPECT_NE(why.find("6.0 ms newer than the newest"), std::string::npos) << why;
  EXPECT_FALSE(b.at(200 * kMs, &why));
  EXPECT_NE(why.find("180.0 ms apart"), std::string::npos) << why;
  // Within the extrapolation tolerance: the end states.
  ASSERT_TRUE(b.at(304 * kMs));
  EXPECT_DOUBLE_EQ(b.at(304 * kMs)->q[0], 2.0);
  ASSERT_TRUE(b.at(97 * kMs));
  EXPECT_DOUBLE_EQ(b.at(97 * kMs)->q[0], 0.0);
  EXPECT_NEAR(b.at(110 * kMs)->q[0], 0.5, 1e-12);
}

TEST(StateBuffer, KeepsOrderReplacesDuplicatesAndForgetsPastItsHorizon) {
  StateBufferOptions o;
  o.horizon_ns = 1000 * kMs;
  StateBuffer b(o);
  b.add(state(200 * kMs, 0, 0, 2));
  b.add(state(100 * kMs, 0, 0, 1));  // late, out of order
  b.add(state(150 * kMs, 0, 0, 9));
  b.add(state(150 * kMs, 0, 0, 1.5));  // the same stamp again: replaces
  EXPECT_EQ(b.size(), 3u);
  EXPECT_NEAR(b.at(125 * kMs)->q[0], 1.25, 1e-12);
  EXPECT_NEAR(b.at(175 * kMs)->q[0], 1.75, 1e-12);
  for (int i = 3; i <= 20; ++i) b.add(state(i * 100 * kMs, 0, 0, i));
  EXPECT_EQ(b.newest_ns(), 2000 * kMs);
  EXPECT_GE(b.oldest_ns(), 1000 * kMs) << "older than the horizon: dropped";
  EXPECT_LE(b.size(), 11u);
}

TEST(StateBuffer, RejectsNonFiniteStatesAndOtherJointCounts) {
  StateBuffer b;
  b.add(state(0, 0, 0, 0));
  auto bad = state(10 * kMs, 0, 0, 0);
  bad.q[1] = std::nan("");
  EXPECT_THROW(b.add(bad), std::invalid_argument);
  auto pose = state(10 * kMs, 0, 0, 0);
  pose.X_WS.translation().y() = INFINITY;
  EXPECT_THROW(b.add(pose), std::invalid_argument);
  auto other = state(10 * kMs, 0, 0, 0);
  other.q = Eigen::Vector3d::Zero();
  EXPECT_THROW(b.add(other), std::invalid_argument);
  EXPECT_EQ(b.size(), 1u) << "what was held is kept";
}

}  // namespace
