// afford-ik as a DDS service: a feasible target is solved (and checked here with FK), an
// unreachable one comes back "infeasible" within its budget, malformed requests are bad requests.
#include <cmath>

#include <gtest/gtest.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/service.hpp>
#include <afford/ik/ik.hpp>
#include <afford/ik/messages.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/ik_traits.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/robot/kinematics.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::msg::IkReply;
using afford::msg::IkRequest;

const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";

afford::msg::IkTarget target(const std::string& eef, const Eigen::Isometry3d& X_SW) {
  afford::msg::IkTarget t;
  t.end_effector(eef);
  t.name("target");
  t.tsr().X_SW(afford::msg::to_msg(X_SW));
  t.tsr().T_we(afford::msg::to_msg(Eigen::Isometry3d::Identity()));
  return t;  // bounds all 0: exactly X_SW
}

TEST(IkService, SolvesReportsInfeasibleAndRefusesBadRequests) {
  afford::testing::Child service({afford::testing::bin("afford-ik")});
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  afford::ServiceClient<IkRequest, IkReply> client(node, "afford/ik/solve");
  ASSERT_TRUE(client.wait_for_server(20s)) << service.stderr_text();

  const auto robot = afford::robot::Robot::load(kRobot);
  const afford::reachability::Generator gen(robot, afford::reachability::GenerationOptions{});
  afford::reachability::Generator::Sample s;
  for (uint64_t i = 0; !(s.valid && s.quality >= 0.3); ++i) s = gen.sample(i);
  IkRequest req;
  req.targets().push_back(target("right_hand", s.X_SE));
  auto r = client.call(req, 20s);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.reply.status(), "solved") << r.reply.solver_status();
  ASSERT_EQ(r.reply.q().size(), static_cast<size_t>(robot.model.dof()));
  EXPECT_EQ(r.reply.joint_names(), robot.model.joint_names());
  for (const auto& x : r.reply.residuals())
    EXPECT_TRUE(x.satisfied()) << x.name() << " " << x.value();
  // The hand where it was asked, by FK here.
  const afford::ik::WholeBodyIk local(robot);
  const auto& lf = robot.description.end_effector("left_foot");
  const auto& rh = robot.description.end_effector("right_hand");
  afford::robot::RobotData d(robot.model);
  afford::robot::forward_kinematics(
      robot.model, d, Eigen::Map<const Eigen::VectorXd>(r.reply.q().data(), robot.model.dof()),
      afford::robot::Root{lf.link, local.X_S_left_sole() * lf.X_LE.inverse()});
  EXPECT_LT(((afford::robot::frame_pose(robot.model, d, rh.link) * rh.X_LE).translation() -
             s.X_SE.translation())
                .norm(),
            1e-3);
  ASSERT_EQ(r.reply.tcp_poses().size(), 1u);
  EXPECT_LT(
      (afford::msg::from_msg(r.reply.tcp_poses()[0]).translation() - s.X_SE.translation()).norm(),
      1e-3);
  EXPECT_TRUE(std::isinf(r.reply.scene_clearance_m())) << "no obstacles: no clearance";
  // The same target with a floor as the scene (the stance soles stand on it): solved, the
  // clearance reported over DDS as the library computes it.
  afford::ik::Obstacle floor;
  floor.name = "floor";
  floor.shape = {afford::robot::CollisionShape::Kind::box, Eigen::Matrix3d::Identity(),
                 Eigen::Vector3d(0, 0, -0.025), Eigen::Vector3d(4, 4, 0.05)};
  req.obstacles().push_back(afford::ik::to_msg(floor));
  r = client.call(req, 20s);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.reply.status(), "solved");
  EXPECT_GT(r.reply.scene_clearance_m(), 0.0) << r.reply.scene_clearance_between();
  EXPECT_NE(r.reply.scene_clearance_between().find("/ floor"), std::string::npos);
  req.obstacles()[0].shape("cone");
  r = client.call(req, 20s);
  EXPECT_EQ(r.status, afford::CallStatus::bad_request);
  EXPECT_NE(r.error.find("'cone' is none of box, capsule, sphere"), std::string::npos) << r.error;
  req.obstacles().clear();

  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3, 0, 1);
  req.targets() = {target("right_hand", far)};
  req.time_budget_s(0.5);
  r = client.call(req, 20s);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.reply.status(), "infeasible");
  // Its budget is CPU time; however loaded the machine, the wall ceiling ends it (and one
  // iteration after it).
  EXPECT_LT(r.reply.solve_time_s(),
            afford::ik::kCpuBudgetWallCeiling * afford::ik::effective_budget_s(0.5) + 0.5);

  req.targets() = {target("tentacle", far)};
  r = client.call(req, 20s);
  EXPECT_EQ(r.status, afford::CallStatus::bad_request);
  EXPECT_NE(r.error.find("tentacle"), std::string::npos) << r.error;
  req.targets() = {target("right_hand", far)};
  req.seeds().push_back({1.0, 2.0});
  r = client.call(req, 20s);
  EXPECT_EQ(r.status, afford::CallStatus::bad_request);
  EXPECT_NE(r.error.find("a seed has 2 values"), std::string::npos) << r.error;
  EXPECT_EQ(service.stop(), afford::kExitOk);
}

}  // namespace
