// Fig. 10 of the paper on the staircase scene, end to end without DDS: the robot's head view ->
// perception -> affordance hypotheses (coarse maps generated here) -> whole-body IK for (left) the
// grasp of the handrail, (right) the handrail and a support of the right foot on the first step.
#include <gtest/gtest.h>

#include <afford/affordances/hypotheses.hpp>
#include <afford/ik/ik.hpp>
#include <afford/reachability/generator.hpp>

#include "scene_accuracy.hpp"

namespace {

namespace aff = afford::affordances;
namespace per = afford::perception;
namespace reach = afford::reachability;

const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";

TEST(StaircaseIk, Figure10Configurations) {
  const auto robot = afford::robot::Robot::load(kRobot);
  const auto files = reach::generate_maps(
      robot, {reach::coarse_options("right_hand"), reach::coarse_options("right_foot")},
      "/tmp/afford-stair-ik-" + std::to_string(::getpid()) + "-");
  const auto store =
      std::make_shared<reach::MapStore>(files, robot.model.name(), robot.model.urdf_hash());
  const auto scene = afford::sim::Scene::load(std::string(AFFORD_SCENES_DIR) + "/staircase.yaml");
  const auto cloud = afford::test::render_cloud(scene, "robot_head_step", 3);
  per::Segmenter seg;
  const auto prims =
      seg.segment(cloud, afford::test::up_in_camera(scene, "robot_head_step")).primitives;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.65, -0.25, 0.0);
  const Eigen::Isometry3d X_SC = X_WS.inverse() * scene.camera("robot_head_step").X_WC;
  const aff::HypothesisGenerator gen(aff::RuleSet::load(aff::default_rules_path()),
                                     robot.description, store);
  const auto hs = gen.generate(prims, X_SC);

  // The right hand's most stable hold on a handrail, and the right foot's support on the first
  // tread.
  const aff::Hypothesis* hold = nullptr;
  const aff::Hypothesis* step = nullptr;
  for (const auto& h : hs) {
    if (h.affordance == "hold" && h.end_effector == "right_hand" && h.reachable &&
        (!hold || h.best_stability > hold->best_stability)) {
      hold = &h;
    }
    if (h.affordance == "support" && h.end_effector == "right_foot" &&
        std::abs(h.tsr.X_SW.translation().z() - 0.17) < 0.03) {
      step = &h;
    }
  }
  ASSERT_NE(hold, nullptr) << "a reachable hold hypothesis on a handrail";
  ASSERT_NE(step, nullptr) << "a support hypothesis of the right foot on the first step";

  const afford::ik::WholeBodyIk solver(robot);
  afford::ik::Request grasp;
  grasp.targets.push_back(afford::ik::target_of(*hold));
  grasp.time_budget_s = 5.0;
  const auto r1 = solver.solve(grasp);
  EXPECT_EQ(r1.status, afford::ik::Result::Status::solved) << r1.solver_status;
  for (const auto& res : r1.residuals)
    EXPECT_TRUE(res.satisfied()) << "grasp: " << res.name << " " << res.value;
  RecordProperty("grasp_solve_s", std::to_string(r1.solve_time_s));

  afford::ik::Request both = grasp;
  both.targets.push_back(afford::ik::target_of(*step));
  const auto r2 = solver.solve(both);
  EXPECT_EQ(r2.status, afford::ik::Result::Status::solved) << r2.solver_status;
  for (const auto& res : r2.residuals)
    EXPECT_TRUE(res.satisfied()) << "grasp + step: " << res.name << " " << res.value;
  std::printf(
      "Fig. 10: grasp %s in %.2f s (%d seeds, stability %.2f); grasp + step %s in %.2f s (%d "
      "seeds, stability %.2f)\n",
      to_string(r1.status), r1.solve_time_s, r1.seeds_tried, r1.stability_index,
      to_string(r2.status), r2.solve_time_s, r2.seeds_tried, r2.stability_index);
}

}  // namespace
