// Affordances on the shipped scenes, through the simulated camera (the robot's head view) and
// perception, with coarse reachability maps of the bundled robot generated for the test:
// staircase -> support on the steps, hold on the handrails, lean on the side wall; table -> support
// on the table top and the seat, lean on the wall, grasp on the objects; swing door -> lean on both
// wings. What is out of reach (the far walls) is in H, not in H_R.
#include <gtest/gtest.h>

#include <afford/affordances/hypotheses.hpp>
#include <afford/reachability/generator.hpp>

#include "scene_accuracy.hpp"

namespace {

namespace aff = afford::affordances;
namespace per = afford::perception;
namespace reach = afford::reachability;

const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";
const std::string kScenes = AFFORD_SCENES_DIR;

class SceneAffordances : public ::testing::Test {
 protected:
  // Stability maps of both hands and the right foot: 1.5 M samples each, 10 cm / 3x3x6 grid (~2 s
  // each).
  static void SetUpTestSuite() {
    const auto robot = afford::robot::Robot::load(kRobot);
    std::vector<reach::GenerationOptions> o;
    for (const char* eef : {"right_hand", "left_hand", "right_foot"})
      o.push_back(reach::coarse_options(eef));
    const auto files =
        reach::generate_maps(robot, o, "/tmp/afford-scene-aff-" + std::to_string(::getpid()) + "-");
    store_ = std::make_shared<reach::MapStore>(files, robot.model.name(), robot.model.urdf_hash());
  }
  static void TearDownTestSuite() { store_.reset(); }

  struct View {
    std::vector<per::Primitive> primitives;
    std::vector<aff::Hypothesis> hypotheses;
    Eigen::Isometry3d X_SC;
    // The primitive's centroid in the stance frame.
    Eigen::Vector3d where(int id) const { return X_SC * primitives[id].centroid_S; }
  };

  // The robot stands at (x, y) of the world, facing +x; its head camera is the scene's robot_head.
  static View run(const std::string& scene_name, double x, double y) {
    const auto scene = afford::sim::Scene::load(kScenes + "/" + scene_name + ".yaml");
    const auto cloud = afford::test::render_cloud(scene, "robot_head", 3);
    per::Segmenter seg;
    View v;
    v.primitives = seg.segment(cloud, afford::test::up_in_camera(scene, "robot_head")).primitives;
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.translation() = Eigen::Vector3d(x, y, 0.0);
    v.X_SC = X_WS.inverse() * scene.camera("robot_head").X_WC;
    const auto robot = afford::robot::Robot::load(kRobot);
    const aff::HypothesisGenerator gen(
        aff::RuleSet::load(std::string(AFFORD_RULES_DIR) + "/table1.yaml"), robot.description,
        store_);
    v.hypotheses = gen.generate(v.primitives, v.X_SC);
    return v;
  }

  // Hypotheses of an affordance on primitives whose stance-frame centroid satisfies `where`.
  template <class Pred>
  static std::vector<const aff::Hypothesis*> find(const View& v, const std::string& affordance,
                                                  Pred where) {
    std::vector<const aff::Hypothesis*> out;
    for (const auto& h : v.hypotheses) {
      if (h.affordance == affordance && where(v.where(h.primitive), v.primitives[h.primitive]))
        out.push_back(&h);
    }
    return out;
  }
  static bool any_reachable(const std::vector<const aff::Hypothesis*>& hs) {
    for (const auto* h : hs) {
      if (h->reachable) return true;
    }
    return false;
  }

  static std::shared_ptr<const reach::MapStore> store_;
};
std::shared_ptr<const reach::MapStore> SceneAffordances::store_;

TEST_F(SceneAffordances, Staircase) {
  const auto v = run("staircase", 0.55, -0.05);
  // Stance at (0.55, -0.05): steps from x = 0.45 m ahead, treads 0.17 m apart; handrails 0.5 m to
  // either side.
  int treads = 0;
  for (double z : {0.17, 0.34, 0.51, 0.68}) {
    treads += !find(v, "support", [&](const Eigen::Vector3d& p, const per::Primitive&) {
                 return std::abs(p.z() - z) < 0.03;
               }).empty();
  }
  EXPECT_GE(treads, 3) << "support on the steps";
  const auto rails = find(v, "hold", [](const Eigen::Vector3d&, const per::Primitive& p) {
    return p.type == per::PrimitiveType::cylinder;
  });
  EXPECT_GE(rails.size(), 2u);
  EXPECT_TRUE(any_reachable(rails)) << "hold on a handrail";
  EXPECT_TRUE(any_reachable(find(v, "lean", [](const Eigen::Vector3d& p, const per::Primitive&) {
    return p.y() > 0.4 && p.x() < 1.5;
  }))) << "lean on the side wall";
  const auto back =
      find(v, "lean", [](const Eigen::Vector3d& p, const per::Primitive&) { return p.x() > 2.2; });
  ASSERT_FALSE(back.empty()) << "the back wall, 2.45 m ahead, is in H";
  EXPECT_FALSE(any_reachable(back)) << "... but not in H_R";
}

TEST_F(SceneAffordances, Table) {
  const auto v = run("table", 0.55, 0.0);
  const auto top = find(v, "support", [](const Eigen::Vector3d& p, const per::Primitive&) {
    return std::abs(p.z() - 0.76) < 0.03;
  });
  ASSERT_FALSE(top.empty());
  EXPECT_TRUE(any_reachable(top)) << "support on the table top, 0.45 m ahead";
  EXPECT_FALSE(find(v, "support",
                    [](const Eigen::Vector3d& p, const per::Primitive&) {
                      return std::abs(p.z() - 0.47) < 0.03;
                    })
                   .empty())
      << "support on the chair's seat";
  const auto wall =
      find(v, "lean", [](const Eigen::Vector3d& p, const per::Primitive&) { return p.x() > 1.5; });
  ASSERT_FALSE(wall.empty()) << "lean on the wall (1.7 m ahead) is in H";
  EXPECT_FALSE(any_reachable(wall)) << "... but not in H_R";
  int objects = 0;
  for (const auto& p : v.primitives) {
    if (p.type != per::PrimitiveType::cylinder) continue;
    objects += any_reachable(find(
        v, "grasp", [&](const Eigen::Vector3d&, const per::Primitive& q) { return q.id == p.id; }));
  }
  EXPECT_GE(objects, 2) << "grasp on the can, the mug, the bottle";
}

TEST_F(SceneAffordances, SwingDoor) {
  const auto v = run("swing-door", 0.9, 0.0);
  std::set<int> wings;
  for (const auto& h : v.hypotheses) {
    if (h.affordance == "lean" && h.reachable) wings.insert(h.primitive);
  }
  EXPECT_GE(wings.size(), 2u) << "lean on both wings";
  bool left = false, right = false;
  for (int id : wings) {
    left |= v.where(id).y() > 0.05;
    right |= v.where(id).y() < -0.05;
  }
  EXPECT_TRUE(left && right);
}

}  // namespace
