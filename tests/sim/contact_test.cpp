// The contact simulation of verification: the swing door of Fig. 12 (a locked wing resists like a
// wall, the free wing turns away with almost no force), a movable board on its spring and at its
// travel limit, and the wrench as a wrist sensor measures it.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <afford/sim/contact.hpp>

namespace {

namespace sim = afford::sim;
const std::string kScenes = AFFORD_SCENES_DIR;
constexpr double kDeg = std::numbers::pi / 180.0;

const sim::Object& object(const sim::Scene& s, const std::string& name) {
  for (const auto& o : s.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

TEST(ContactSim, LockedWingResistsLikeAWall) {
  const auto scene = sim::Scene::load(kScenes + "/swing-door.yaml");
  const sim::ContactSim contact(scene);
  // The locked left wing's face towards the robot is at x = 1.48; the probe (r = 1 cm) 1 mm in.
  const auto c = contact.at({1.48 - 0.01 + 0.001, 0.3, 1.0});
  ASSERT_TRUE(c.touching);
  EXPECT_EQ(c.object, "door_left");
  EXPECT_NEAR(c.f_W.x(), -20.0, 1e-6);  // 20 kN/m x 1 mm, pushing the hand back
  EXPECT_NEAR(c.f_W.tail<2>().norm(), 0.0, 1e-9);
  EXPECT_EQ(c.displacement, 0.0);
  EXPECT_NEAR(c.p_W.x(), 1.48, 1e-9);
  EXPECT_FALSE(contact.at({1.48 - 0.011, 0.3, 1.0}).touching) << "1 mm short of the surface";
}

TEST(ContactSim, FreeWingTurnsAwayInTorqueBalance) {
  const auto scene = sim::Scene::load(kScenes + "/swing-door.yaml");
  const sim::ContactSim contact(scene);
  const auto& wing = object(scene, "door_right");
  // A point on the wing's face towards the robot, 0.4 m from the hinge, pushed 3 cm in along
  // the face's normal.
  const Eigen::Vector3d face_W = wing.X_WO * Eigen::Vector3d(-0.02, 0.1, 0.0);
  const Eigen::Vector3d n_W = wing.X_WO.linear() * Eigen::Vector3d(-1, 0, 0);
  const auto c = contact.at(face_W + n_W * (0.01 - 0.03));
  ASSERT_TRUE(c.touching);
  EXPECT_EQ(c.object, "door_right");
  // About 3 cm / 0.4 m = 0.075 rad of turn; the force only what the 0.5 N m/rad spring needs.
  EXPECT_NEAR(c.displacement, 0.075, 0.01);
  const double lever = 0.4;
  EXPECT_LT(c.f_W.norm(), 0.5 * c.displacement / lever * 1.2);
  EXPECT_GT(c.f_W.norm(), 0.0);
  const Eigen::Vector3d hinge_W = wing.X_WO * wing.physics.hinge_point_O;
  const double torque = (c.p_W - hinge_W).cross(-c.f_W).z();
  EXPECT_NEAR(std::abs(torque), wing.physics.stiffness * c.displacement, 1e-6) << "torque balance";
  EXPECT_FALSE(c.at_travel_limit);
}

sim::Scene board(double stiffness, double travel) {
  sim::Scene s;
  sim::Object o;
  o.name = "board";
  o.shape = sim::Shape::box;
  o.size = {0.1, 0.5, 0.5};  // thicker than any push: the probe never reaches past its middle
  o.X_WO.translation() = Eigen::Vector3d(1.0, 0.0, 1.0);
  o.physics.kind = sim::Physics::Kind::movable;
  o.physics.stiffness = stiffness;
  o.physics.max_travel = travel;
  s.objects.push_back(o);
  return s;
}

TEST(ContactSim, MovableBoardOnItsSpringThenAtItsTravel) {
  const auto s = board(1000.0, 0.02);
  const sim::ContactSim contact(s);
  const double face = 1.0 - 0.05, r = 0.01;
  // 5 mm in: the contact (20 kN/m) and the board's spring (1 kN/m) in series.
  auto c = contact.at({face - r + 0.005, 0.0, 1.0});
  const double x = 20000.0 * 0.005 / 21000.0;
  EXPECT_NEAR(c.displacement, x, 1e-9);
  EXPECT_NEAR(c.f_W.x(), -1000.0 * x, 1e-6);
  EXPECT_FALSE(c.at_travel_limit);
  // 30 mm in: the board stops after 20 mm and the rest is the stiff contact.
  c = contact.at({face - r + 0.030, 0.0, 1.0});
  EXPECT_TRUE(c.at_travel_limit);
  EXPECT_NEAR(c.displacement, 0.02, 1e-12);
  EXPECT_NEAR(c.f_W.x(), -20000.0 * 0.010, 1e-6);
  // A board with no spring and no limit goes along with the hand: (almost) no force.
  const auto loose = board(0.0, 0.0);
  const sim::ContactSim free(loose);
  c = free.at({face - r + 0.030, 0.0, 1.0});
  EXPECT_TRUE(c.touching);
  EXPECT_LT(c.f_W.norm(), 1e-6);
  EXPECT_NEAR(c.displacement, 0.030, 1e-9);
}

TEST(ContactSim, WrenchAtTheWristSensor) {
  sim::Contact c;
  c.touching = true;
  c.p_W = {1.0, 0.0, 1.0};
  c.f_W = {-20.0, 0.0, 0.0};
  // A sensor 10 cm behind the contact and 5 cm below, turned 90 deg about z.
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.9, 0.0, 0.95);
  X_WS.linear() = Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto w = sim::ContactSim::wrench_at_sensor(c, X_WS);
  // The sensor's x is world y and its y world -x. F = (-20, 0, 0) in W is (0, 20, 0) in S; the
  // torque r x F = (0.1, 0, 0.05) x (-20, 0, 0) = (0, -1, 0) in W is (-1, 0, 0) in S.
  EXPECT_NEAR(w[0], 0.0, 1e-12);
  EXPECT_NEAR(w[1], 20.0, 1e-12);
  EXPECT_NEAR(w[2], 0.0, 1e-12);
  EXPECT_NEAR(w[3], -1.0, 1e-12);
  EXPECT_NEAR(w[4], 0.0, 1e-12);
  EXPECT_NEAR(w[5], 0.0, 1e-12);
  EXPECT_EQ(sim::ContactSim::wrench_at_sensor(sim::Contact{}, X_WS),
            (Eigen::Matrix<double, 6, 1>::Zero()));
}

}  // namespace
