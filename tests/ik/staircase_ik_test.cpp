// Fig. 10 of the paper on the staircase scene, end to end without DDS: the robot's head view ->
// perception -> affordance hypotheses (coarse maps generated here) -> whole-body IK for (left) the
// grasp of the handrail, (right) the handrail and a support of the right foot on the first step.
#include <gtest/gtest.h>

#include <afford/affordances/hypotheses.hpp>
#include <afford/ik/ik.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/robot/collision.hpp>
#include <afford/robot/stability.hpp>

#include <afford/ik/messages.hpp>
#include <afford/msg/ik_traits.hpp>
#include <nlohmann/json.hpp>

#include "scene_accuracy.hpp"
#include "test_support.hpp"

namespace {

namespace aff = afford::affordances;
namespace per = afford::perception;
namespace reach = afford::reachability;

// Issue 17, point 1: a hold's palm lies on the rail's surface. From a solution's joint values and
// the scene file alone: the TCP's distance to the true rail axis, and how deep the hand's collision
// shapes reach into the true rail.
struct PalmOnRail {
  double axis_distance_m = 0;
  double depth_m = 0;
};

PalmOnRail palm_on_rail(const afford::robot::Robot& robot, const afford::ik::WholeBodyIk& solver,
                        const Eigen::VectorXd& q, const afford::sim::Object& rail,
                        const Eigen::Isometry3d& X_WS) {
  namespace rb = afford::robot;
  rb::RobotData data(robot.model);
  rb::forward_kinematics(robot.model, data, q, solver.root());
  const auto& eef = robot.description.end_effector("right_hand");
  const Eigen::Isometry3d X_SO = X_WS.inverse() * rail.X_WO;
  const Eigen::Vector3d v =
      (rb::frame_pose(robot.model, data, eef.link) * eef.X_LE).translation() - X_SO.translation();
  const Eigen::Vector3d axis = X_SO.linear().col(2);
  PalmOnRail out;
  out.axis_distance_m = (v - v.dot(axis) * axis).norm();
  // The hand: the TCP's nearest link with collision shapes.
  int hand = eef.link;
  while (hand >= 0 && robot.model.links()[static_cast<std::size_t>(hand)].collision.empty())
    hand = robot.model.links()[static_cast<std::size_t>(hand)].parent;
  const rb::PlacedShape rail_S{rb::CollisionShape::Kind::cylinder, X_SO.linear(),
                               X_SO.translation(), Eigen::Vector3d(rail.radius, rail.length, 0)};
  for (const auto& s : rb::link_shapes(robot.model, data)) {
    if (s.link == hand) out.depth_m = std::max(out.depth_m, rb::penetration_depth(s.shape, rail_S));
  }
  return out;
}

// Issue 17, point 2: how deep any link of a solution reaches into the true scene (from the joint
// values and the scene file alone).
struct Deepest {
  double depth_m = 0;
  std::string link = "none", object = "none";
};

Deepest deepest_into_scene(const afford::robot::Robot& robot, const afford::ik::WholeBodyIk& solver,
                           const Eigen::VectorXd& q, const afford::sim::Scene& scene,
                           const Eigen::Isometry3d& X_WS) {
  namespace rb = afford::robot;
  rb::RobotData data(robot.model);
  rb::forward_kinematics(robot.model, data, q, solver.root());
  Deepest out;
  for (const auto& o : scene.objects) {
    const Eigen::Isometry3d X_SO = X_WS.inverse() * o.X_WO;
    const bool box = o.shape == afford::sim::Shape::box;
    const rb::PlacedShape shape{
        box ? rb::CollisionShape::Kind::box : rb::CollisionShape::Kind::cylinder, X_SO.linear(),
        X_SO.translation(), box ? o.size : Eigen::Vector3d(o.radius, o.length, 0)};
    for (const auto& s : rb::link_shapes(robot.model, data)) {
      const double d = rb::penetration_depth(s.shape, shape);
      if (d > out.depth_m)
        out = {d, robot.model.links()[static_cast<std::size_t>(s.link)].name, o.name};
    }
  }
  return out;
}

// Issue 17, point 2b: the smallest inward distance of the right sole's corners to the first tread,
// true (world x 1.0-1.28, y +-0.5 at z 0.17) and as perceived (the hypothesis's outline), and how
// far the corners are off the tread's height.
struct SoleOnTread {
  double true_inside_m = 1e9, perceived_inside_m = 1e9, height_error_m = 0;
};

SoleOnTread sole_on_tread(const afford::robot::Robot& robot, const afford::ik::WholeBodyIk& solver,
                          const Eigen::VectorXd& q, const aff::Hypothesis& step,
                          const Eigen::Isometry3d& X_WS) {
  namespace rb = afford::robot;
  rb::RobotData data(robot.model);
  rb::forward_kinematics(robot.model, data, q, solver.root());
  const auto& rf = robot.description.end_effector("right_foot");
  const Eigen::Isometry3d X_SE = rb::frame_pose(robot.model, data, rf.link) * rf.X_LE;
  SoleOnTread out;
  for (const auto& c : rf.contacts_E) {
    const Eigen::Vector3d p_W = X_WS * X_SE * c;
    out.true_inside_m =
        std::min({out.true_inside_m, p_W.x() - 1.0, 1.28 - p_W.x(), 0.5 - std::abs(p_W.y())});
    out.height_error_m = std::max(out.height_error_m, std::abs(p_W.z() - 0.17));
    const Eigen::Vector3d p_w = step.tsr.X_SW.inverse() * (X_SE * c);
    const auto& o = step.outline_W;
    for (std::size_t i = 0; i < o.size(); ++i) {
      const Eigen::Vector2d d = (o[(i + 1) % o.size()] - o[i]).normalized();
      out.perceived_inside_m = std::min(out.perceived_inside_m,
                                        Eigen::Vector2d(-d.y(), d.x()).dot(p_w.head<2>() - o[i]));
    }
  }
  return out;
}

const afford::sim::Object& object(const afford::sim::Scene& scene, const std::string& name) {
  for (const auto& o : scene.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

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
  grasp.obstacles = afford::ik::obstacles_of(prims, X_SC);  // the scene as perceived
  const auto r1 = solver.solve(grasp);
  EXPECT_EQ(r1.status, afford::ik::Result::Status::solved) << r1.solver_status;
  for (const auto& res : r1.residuals)
    EXPECT_TRUE(res.satisfied()) << "grasp: " << res.name << " " << res.value;
  RecordProperty("grasp_solve_s", std::to_string(r1.solve_time_s));
  const auto& rail = object(scene, "handrail_right");
  constexpr double kPalmTolerance = 0.005;  // issue 17: r +- 5 mm, at most 5 mm into the rail
  const auto check_palm = [&](const afford::ik::Result& r, const char* what) {
    const PalmOnRail palm = palm_on_rail(robot, solver, r.q, rail, X_WS);
    EXPECT_NEAR(palm.axis_distance_m, rail.radius, kPalmTolerance) << what;
    EXPECT_LE(palm.depth_m, kPalmTolerance) << what;
    std::printf("%s: TCP %.4f m from the rail's axis (radius %.3f), hand %.4f m into the rail\n",
                what, palm.axis_distance_m, rail.radius, palm.depth_m);
  };
  check_palm(r1, "grasp");
  // The same hold through `afford service call` (a user's way to the IK service, issue 24):
  // the request as JSON, solved by afford-ik, the palm on the rail as above.
  {
    afford::testing::Child ik({afford::testing::bin("afford-ik"), "--set", "robot=" + kRobot});
    const auto msg = afford::ik::to_msg(grasp);
    nlohmann::ordered_json j;
    afford::MessageTraits<afford::msg::IkRequest>::support().to_json(j, &msg,
                                                                     afford::JsonOptions{0});
    j.erase("rpc");  // the tool fills it
    const auto call =
        afford::testing::run({afford::testing::bin("afford"), "service", "call", "afford/ik/solve",
                              j.dump(), "--json", "--wait", "60", "--timeout", "120"},
                             std::chrono::seconds(240));
    ASSERT_EQ(call.exit_code, 0) << call.err << ik.stderr_text();
    const auto reply = nlohmann::json::parse(call.out);
    EXPECT_EQ(reply["status"], "solved") << reply["solver_status"];
    afford::ik::Result via_cli = r1;
    via_cli.q = Eigen::Map<const Eigen::VectorXd>(reply["q"].get<std::vector<double>>().data(),
                                                  static_cast<long>(reply["q"].size()));
    check_palm(via_cli, "grasp via afford service call");
  }
  constexpr double kMaxDepth = 0.01;  // issue 17: no link more than 1 cm into the true scene
  const auto check_scene = [&](const afford::ik::Result& r, const char* what) {
    const Deepest d = deepest_into_scene(robot, solver, r.q, scene, X_WS);
    EXPECT_LE(d.depth_m, kMaxDepth) << what << ": " << d.link << " into " << d.object;
    std::printf(
        "%s: deepest into the true scene %.4f m (%s / %s); clearance to the perceived "
        "scene %.3f m (%s)\n",
        what, d.depth_m, d.link.c_str(), d.object.c_str(), r.scene_clearance_m,
        r.scene_clearance_between.c_str());
  };
  check_scene(r1, "grasp");

  afford::ik::Request both = grasp;
  both.targets.push_back(afford::ik::target_of(*step));
  const auto r2 = solver.solve(both);
  EXPECT_EQ(r2.status, afford::ik::Result::Status::solved) << r2.solver_status;
  for (const auto& res : r2.residuals)
    EXPECT_TRUE(res.satisfied()) << "grasp + step: " << res.name << " " << res.value;
  check_palm(r2, "grasp + step");
  check_scene(r2, "grasp + step");
  // The whole sole on the tread, 1 cm inside the perceived outline (the IK's margin, to its 1 mm
  // tolerance), on the true tread, flat on its height.
  const SoleOnTread sole = sole_on_tread(robot, solver, r2.q, *step, X_WS);
  EXPECT_GE(sole.perceived_inside_m, both.contact_margin_m - 1e-3);
  EXPECT_GE(sole.true_inside_m, 0.0);
  EXPECT_LE(sole.height_error_m, 0.01);
  std::printf(
      "grasp + step: sole corners %.4f m inside the perceived tread, %.4f m inside the true "
      "one, %.4f m off its height\n",
      sole.perceived_inside_m, sole.true_inside_m, sole.height_error_m);
  // The CoM over the supported contacts: the left sole alone while the right one steps.
  {
    namespace rb = afford::robot;
    rb::RobotData data(robot.model);
    rb::forward_kinematics(robot.model, data, r2.q, solver.root());
    std::vector<Eigen::Vector3d> left;
    for (const auto& c : robot.description.end_effector("left_foot").contacts_E)
      left.push_back(solver.X_S_left_sole() * c);
    EXPECT_GE(rb::signed_distance(rb::support_polygon(left),
                                  rb::center_of_mass(robot.model, data).head<2>()),
              both.stability_margin_m - 1e-4);
  }
  std::printf(
      "Fig. 10: grasp %s in %.2f s (%d seeds, stability %.2f); grasp + step %s in %.2f s (%d "
      "seeds, stability %.2f)\n",
      to_string(r1.status), r1.solve_time_s, r1.seeds_tried, r1.stability_index,
      to_string(r2.status), r2.solve_time_s, r2.seeds_tried, r2.stability_index);
}

}  // namespace
