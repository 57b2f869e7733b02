// The robot's links for Foxglove's URDF layer: composed from world along the URDF's tree, the
// frames put the anchor foot's TCP where afford/robot/state says it is, and the hand where the
// model's kinematics put it at those joints.
#include <afford/viewer/robot_frames.hpp>

#include <map>

#include <gtest/gtest.h>

#include <afford/robot/kinematics.hpp>

#include "cdr_reader.hpp"

namespace {

namespace msg = afford::msg;
namespace rb = afford::robot;

msg::Pose pose(double x, double y, double z) {
  msg::Pose p;
  p.position().x(x);
  p.position().y(y);
  p.position().z(z);
  p.orientation().w(1);
  return p;
}

TEST(RobotFrames, TheTreeFromWorldPutsTheFootWhereTheStateSays) {
  const auto robot = rb::Robot::load(rb::bundled_robot_path());
  afford::viewer::RobotFrames frames(robot);
  msg::RobotState s;
  s.X_WS(pose(0.65, -0.25, 0));
  s.joint_names({"r_elbow"});
  s.positions({-0.7});
  msg::EndEffectorPose foot;
  foot.name("left_foot");
  foot.X_WE(pose(0.65, -0.15, 0));
  s.end_effectors({foot});
  const auto tfs = afford::test::read_frame_transforms(frames.transforms_cdr(s));
  // world -> stance, world -> root, one per other link.
  ASSERT_EQ(tfs.size(), 2 + robot.model.links().size() - 1);
  EXPECT_EQ(tfs[0].parent, "world");
  EXPECT_EQ(tfs[0].child, "stance");
  std::map<std::string, Eigen::Isometry3d> X_W;  // composed from world
  for (const auto& t : tfs) {
    if (t.child == "stance") continue;
    X_W[t.child] = (t.parent == "world" ? Eigen::Isometry3d::Identity() : X_W.at(t.parent)) * t.X;
  }
  const auto& ee = robot.description.end_effector("left_foot");
  const auto& sole = robot.model.links().at(static_cast<std::size_t>(ee.link)).name;
  const Eigen::Isometry3d X_WE = X_W.at(sole) * ee.X_LE;
  EXPECT_NEAR((X_WE.translation() - Eigen::Vector3d(0.65, -0.15, 0)).norm(), 0, 1e-9);
  // The right hand as the model's own kinematics put it at the same joints and root.
  Eigen::VectorXd q = robot.description.rest_posture;
  q[robot.model.joint_index("r_elbow")] = -0.7;
  rb::RobotData data(robot.model);
  rb::forward_kinematics(robot.model, data, q, {ee.link, X_W.at(sole)});
  const auto& hand = robot.description.end_effector("right_hand");
  const auto& hand_link = robot.model.links().at(static_cast<std::size_t>(hand.link)).name;
  EXPECT_NEAR(
      (X_W.at(hand_link).translation() - rb::frame_pose(robot.model, data, hand.link).translation())
          .norm(),
      0, 1e-9);
}

TEST(RobotFrames, WithoutTheAnchorsPoseOnlyTheStance) {
  afford::viewer::RobotFrames frames(rb::Robot::load(rb::bundled_robot_path()));
  msg::RobotState s;
  s.X_WS(pose(1, 2, 0));
  const auto tfs = afford::test::read_frame_transforms(frames.transforms_cdr(s));
  ASSERT_EQ(tfs.size(), 1u);
  EXPECT_EQ(tfs[0].child, "stance");
  EXPECT_NEAR(tfs[0].X.translation().x(), 1, 1e-12);
}

}  // namespace
