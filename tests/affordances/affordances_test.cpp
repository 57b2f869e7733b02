// Affordance rules (Table 1) at the edges of their conditions, bad rules files, Eq. 5/6 on maps of
// known content, the TSRs of Eq. 7.
#include <cmath>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include <afford/affordances/hypotheses.hpp>
#include <afford/affordances/rules.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/reachability/map.hpp>
#include <afford/robot/description.hpp>

#include "test_support.hpp"

namespace {

namespace aff = afford::affordances;
namespace per = afford::perception;
namespace reach = afford::reachability;
using afford::testing::expect_throw_with;

const std::string kRules = std::string(AFFORD_RULES_DIR) + "/table1.yaml";
const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";

per::Primitive plane(double angle_to_up_deg, double area_m2,
                     const Eigen::Vector3d& centre = {0.3, -0.2, 0.8}, double side = 0.4) {
  per::Primitive p;
  p.type = per::PrimitiveType::plane;
  p.angle_to_up_deg = angle_to_up_deg;
  p.area_m2 = area_m2;
  p.normal_S = Eigen::Vector3d::UnitZ();
  p.X_SP.translation() = centre;
  p.extent_m = {side, side};
  p.hull_P = {
      {-side / 2, -side / 2}, {side / 2, -side / 2}, {side / 2, side / 2}, {-side / 2, side / 2}};
  return p;
}

per::Primitive cylinder(double r, double length) {
  per::Primitive p;
  p.type = per::PrimitiveType::cylinder;
  p.radius_m = r;
  p.length_m = length;
  p.axis_S = Eigen::Vector3d::UnitY();
  p.X_SP.linear() = Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX())
                        .toRotationMatrix();  // z -> y
  p.X_SP.translation() = Eigen::Vector3d(0.35, -0.3, 1.0);
  return p;
}

std::vector<std::string> affordances_of(const aff::RuleSet& rs, const per::Primitive& p) {
  std::vector<std::string> out;
  for (const auto& r : rs.rules) {
    if (rs.matches(r, p)) out.push_back(r.affordance);
  }
  return out;
}

using V = std::vector<std::string>;

TEST(AffordanceRules, Table1AtTheEdgesOfItsConditions) {
  const auto rs = aff::RuleSet::load(kRules);
  ASSERT_EQ(rs.rules.size(), 5u);
  EXPECT_DOUBLE_EQ(rs.tolerance_deg, 15.0);
  // Support: up within 15 deg, area >= 0.03 m^2.
  EXPECT_EQ(affordances_of(rs, plane(15.0, 0.03)),
            V({"support", "grasp"}));  // 0.03 is also a graspable face
  EXPECT_EQ(affordances_of(rs, plane(15.1, 0.03)), V({"grasp"}));
  EXPECT_EQ(affordances_of(rs, plane(0.0, 0.0299)), V({"grasp"}));
  EXPECT_EQ(affordances_of(rs, plane(0.0, 2.0)), V({"support"}));
  // Lean: horizontal normal (90 +- 15 deg), area >= 0.05 m^2.
  EXPECT_EQ(affordances_of(rs, plane(75.0, 0.05)), V({"lean"}));
  EXPECT_EQ(affordances_of(rs, plane(105.0, 1.0)), V({"lean"}));
  EXPECT_EQ(affordances_of(rs, plane(74.9, 1.0)), V({}));
  EXPECT_EQ(affordances_of(rs, plane(90.0, 0.0499)), V({}));
  // Grasp (planar): area in [0.002, 0.04], any orientation.
  EXPECT_EQ(affordances_of(rs, plane(45.0, 0.002)), V({"grasp"}));
  EXPECT_EQ(affordances_of(rs, plane(45.0, 0.0019)), V({}));
  EXPECT_EQ(affordances_of(rs, plane(45.0, 0.0401)), V({}));
  // Grasp (curved): r in [0.015, 0.05], length <= 0.35; hold: r in [0.015, 0.035], length >= 0.3.
  EXPECT_EQ(affordances_of(rs, cylinder(0.033, 0.12)), V({"grasp"}));
  EXPECT_EQ(affordances_of(rs, cylinder(0.05, 0.35)), V({"grasp"}));
  EXPECT_EQ(affordances_of(rs, cylinder(0.0501, 0.2)), V({}));
  EXPECT_EQ(affordances_of(rs, cylinder(0.0149, 0.2)), V({}));
  EXPECT_EQ(affordances_of(rs, cylinder(0.02, 0.32)), V({"grasp", "hold"}));  // a short bar: both
  EXPECT_EQ(affordances_of(rs, cylinder(0.02, 1.4)), V({"hold"}));            // a handrail
  EXPECT_EQ(affordances_of(rs, cylinder(0.035, 0.299)), V({"grasp"}));
  EXPECT_EQ(affordances_of(rs, cylinder(0.0351, 1.0)), V({}));
}

TEST(AffordanceRules, BadRulesFilesAreRefusedWithTheLine) {
  const auto parse = [](const std::string& t) { return aff::RuleSet::parse(t, "r.yaml"); };
  const std::string head = "rules:\n  - {affordance: support, surface: planar, ";
  expect_throw_with<aff::RulesError>(
      [&] { parse(head + "colour: red, end_effectors: [hand], eef_axis: z, along: normal}\n"); },
      {"r.yaml:2", "unknown key 'colour'"});
  expect_throw_with<aff::RulesError>(
      [&] {
        parse(head + "area_m2: [0.5, 0.1], end_effectors: [hand], eef_axis: z, along: normal}\n");
      },
      {"r.yaml:2", "empty (min > max)"});
  expect_throw_with<aff::RulesError>(
      [&] {
        parse(head + "area_m2: [-1, 2], end_effectors: [hand], eef_axis: z, along: normal}\n");
      },
      {"must be >= 0"});
  expect_throw_with<aff::RulesError>(
      [&] {
        parse(head +
              "radius_m: [0.01, 0.02], end_effectors: [hand], eef_axis: z, along: normal}\n");
      },
      {"'radius_m' is no condition of a planar surface"});
  expect_throw_with<aff::RulesError>(
      [&] {
        parse(head + "normal: sideways, end_effectors: [hand], eef_axis: z, along: normal}\n");
      },
      {"normal 'sideways'"});
  expect_throw_with<aff::RulesError>(
      [&] { parse(head + "end_effectors: [hand], eef_axis: w, along: normal}\n"); },
      {"eef_axis must be x, y or z"});
  expect_throw_with<aff::RulesError>(
      [&] { parse(head + "end_effectors: [hand], eef_axis: z, along: axis}\n"); },
      {"a planar rule aligns with the normal"});
  expect_throw_with<aff::RulesError>([&] { parse("tolerance_deg: 60\nrules: []\n"); },
                                     {"tolerance_deg must be in (0, 45)"});
  expect_throw_with<aff::RulesError>([&] { parse("rules: [\n"); }, {"malformed YAML"});
  expect_throw_with<aff::RulesError>([] { aff::RuleSet::load("/nonexistent.yaml"); },
                                     {"cannot read rules file"});
  // An end effector the robot does not have is refused when the generator starts.
  const auto robot = afford::robot::Robot::load(kRobot);
  auto rs = parse(head + "end_effectors: [tentacle], eef_axis: z, along: normal}\n");
  expect_throw_with<aff::RulesError>(
      [&] { aff::HypothesisGenerator(rs, robot.description, nullptr); },
      {"r.yaml:2", "'tentacle'", "armar4_like"});
}

// A map (stability unless said otherwise) of the right hand with a reached cell at each pose.
std::string map_with_cells(const std::vector<std::pair<Eigen::Isometry3d, double>>& cells,
                           const std::string& tag,
                           reach::QualityKind kind = reach::QualityKind::stability) {
  const auto robot = afford::robot::Robot::load(kRobot);
  reach::MapHeader h;
  h.robot_name = robot.model.name();
  h.urdf_hash = robot.model.urdf_hash();
  h.end_effector = "right_hand";
  h.kind = kind;
  h.grid = reach::coarse_options("right_hand").grid;  // 10 cm, 324 orientations
  reach::ReachabilityMap m(h);
  for (const auto& [X, q] : cells) {
    const int64_t i = m.grid().index(X);
    EXPECT_GE(i, 0);
    m.raise(static_cast<uint64_t>(i), reach::ReachabilityMap::quantize(q));
  }
  const std::string f = "/tmp/afford-aff-" + tag + "-" + std::to_string(::getpid()) + ".afrm";
  m.save(f);
  return f;
}

std::string map_with_one_cell(const Eigen::Isometry3d& X_SE, double quality, const std::string& tag,
                              reach::QualityKind kind = reach::QualityKind::stability) {
  return map_with_cells({{X_SE, quality}}, tag, kind);
}

TEST(AffordanceHypotheses, Eq5And6OnAMapOfKnownContent) {
  const auto robot = afford::robot::Robot::load(kRobot);
  // A 0.4 m table top at 0.8 m, centred at (0.3, -0.2): one reached cell above it with the palm
  // down on it (z_eef along the normal: Table 1's support).
  Eigen::Isometry3d X_SE = Eigen::Isometry3d::Identity();
  X_SE.translation() = Eigen::Vector3d(0.35, -0.15, 0.8);
  const auto store = std::make_shared<reach::MapStore>(
      std::vector<std::string>{map_with_one_cell(X_SE, 0.8, "a")});
  aff::HypothesisGenerator gen(aff::RuleSet::load(kRules), robot.description, store);
  const auto table = plane(0.0, 0.16);
  const auto hs = gen.generate({table}, Eigen::Isometry3d::Identity());
  // support for each hand and foot: 4 hypotheses (the table is too big to grasp).
  ASSERT_EQ(hs.size(), 4u);
  const aff::Hypothesis* rh = nullptr;
  for (const auto& h : hs) {
    EXPECT_EQ(h.affordance, "support");
    EXPECT_GT(h.surface_points, 40);
    if (h.end_effector == "right_hand")
      rh = &h;
    else
      EXPECT_FALSE(h.reachable) << h.end_effector << ": no map, nothing reachable (" << h.maps
                                << ")";
  }
  ASSERT_NE(rh, nullptr);
  EXPECT_NEAR(rh->best_stability,
              reach::ReachabilityMap::dequantize(reach::ReachabilityMap::quantize(0.8)), 1e-12);
  EXPECT_TRUE(rh->reachable);
  // The best poses (Sec. 3.3, spread): one of the surface points inside the one reached cell (0.1
  // m: 4 of the 0.05 m grid), never two in one cell.
  ASSERT_EQ(rh->best.size(), 1u);
  for (const auto& b : rh->best) {
    EXPECT_DOUBLE_EQ(b.quality, rh->best_stability);
    EXPECT_LT((b.X_SE.translation() - X_SE.translation()).cwiseAbs().maxCoeff(), 0.1)
        << "within the cell";
    EXPECT_GT(b.X_SE.linear().col(2).dot(Eigen::Vector3d::UnitZ()), std::cos(0.4))
        << "palm on the table";
  }
  // Eq. 6's threshold: a cell of stability 0.15 < sigma = 0.2 leaves the hypothesis unreachable.
  const auto weak = std::make_shared<reach::MapStore>(
      std::vector<std::string>{map_with_one_cell(X_SE, 0.15, "b")});
  aff::HypothesisGenerator gen2(aff::RuleSet::load(kRules), robot.description, weak);
  for (const auto& h : gen2.generate({table}, Eigen::Isometry3d::Identity())) {
    if (h.end_effector == "right_hand") {
      EXPECT_NEAR(h.best_stability, 0.15, 0.003);
      EXPECT_FALSE(h.reachable);
    }
  }
  // The same cell does not count for a palm facing sideways: a wall at the same place (lean).
  auto wall = plane(90.0, 0.16);
  wall.normal_S = -Eigen::Vector3d::UnitX();
  wall.X_SP.linear() =
      Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (const auto& h : gen.generate({wall}, Eigen::Isometry3d::Identity())) {
    EXPECT_EQ(h.affordance, "lean");
    EXPECT_EQ(h.best_stability, 0.0) << h.end_effector;
  }
  // Out of the map's bounds (a far wall): in H, not reachable.
  const auto far = plane(0.0, 0.16, {5.0, 0.0, 0.8});
  const auto hf = gen.generate({far}, Eigen::Isometry3d::Identity());
  ASSERT_FALSE(hf.empty());
  for (const auto& h : hf) EXPECT_FALSE(h.reachable);
}

TEST(AffordanceHypotheses, StabilityFromTheStabilityMapPosesFromTheFusedMap) {
  const auto robot = afford::robot::Robot::load(kRobot);
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  a.translation() = Eigen::Vector3d(0.35, -0.15, 0.8);
  b.translation() = Eigen::Vector3d(0.25, -0.25, 0.8);
  // Stability is high at a, the fused M*S (manipulability too) is best at b: Eq. 5 reports a's
  // stability, the proposed poses are at b (Sec. 3.3).
  const auto store = std::make_shared<reach::MapStore>(
      std::vector<std::string>{map_with_one_cell(a, 0.9, "s"),
                               map_with_one_cell(b, 0.5, "f", reach::QualityKind::fused_product)});
  aff::HypothesisGenerator gen(aff::RuleSet::load(kRules), robot.description, store);
  for (const auto& h : gen.generate({plane(0.0, 0.16)}, Eigen::Isometry3d::Identity())) {
    if (h.end_effector != "right_hand") continue;
    EXPECT_NEAR(h.best_stability, 0.9, 0.003);
    EXPECT_NE(h.maps.find("fused-product"), std::string::npos) << h.maps;
    ASSERT_FALSE(h.best.empty());
    EXPECT_LT((h.best[0].X_SE.translation() - b.translation()).cwiseAbs().maxCoeff(), 0.1);
    EXPECT_NEAR(h.best[0].quality, 0.5, 0.003);
  }
}

TEST(AffordanceHypotheses, TaskSpaceRegionsFollowEq7) {
  const auto robot = afford::robot::Robot::load(kRobot);
  aff::HypothesisGenerator gen(aff::RuleSet::load(kRules), robot.description, nullptr);
  Eigen::Isometry3d X_SC = Eigen::Isometry3d::Identity();
  X_SC.translation() = Eigen::Vector3d(0.1, 0.0, 1.5);
  const auto hs = gen.generate({plane(0.0, 0.16), cylinder(0.02, 1.4)}, X_SC);
  int plane_tsrs = 0, rail_tsrs = 0;
  for (const auto& h : hs) {
    const auto& b = h.tsr.bounds;
    EXPECT_DOUBLE_EQ(b(5, 0), -std::numbers::pi);
    EXPECT_DOUBLE_EQ(b(5, 1), std::numbers::pi);
    EXPECT_TRUE((b.block<2, 2>(3, 0).array() == 0).all());
    if (h.affordance == "support") {
      ++plane_tsrs;
      EXPECT_DOUBLE_EQ(b(0, 1), 0.2);
      EXPECT_DOUBLE_EQ(b(1, 0), -0.2);
      EXPECT_DOUBLE_EQ(b(2, 1), 0.0);
      EXPECT_TRUE(h.tsr.X_SW.translation().isApprox(Eigen::Vector3d(0.4, -0.2, 2.3)));
      EXPECT_TRUE(h.tsr.T_we.linear().isIdentity()) << "z_eef along the normal";
    } else {
      ++rail_tsrs;
      EXPECT_EQ(h.affordance, "hold");
      EXPECT_DOUBLE_EQ(b(2, 1), 0.7);
      // y_eef along the region's z (the rail's axis).
      EXPECT_TRUE(
          (h.tsr.T_we.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
      // The TCP on the palm, the palm on the rail's surface (issue 17): for every displacement,
      // the TCP is at the radius from the axis and z_eef points away from it.
      for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.0}) {
        for (double z : {-0.7, 0.0, 0.3}) {
          const Eigen::Isometry3d X_SE = h.tsr.X_SW * Eigen::Translation3d(0, 0, z) *
                                         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                         h.tsr.T_we;
          const Eigen::Vector3d v = h.tsr.X_SW.inverse() * X_SE.translation();
          EXPECT_NEAR(v.head<2>().norm(), 0.02, 1e-12);
          EXPECT_NEAR(v.z(), z, 1e-12);
          const Eigen::Vector3d z_eef = h.tsr.X_SW.linear().transpose() * X_SE.linear().col(2);
          EXPECT_NEAR(z_eef.head<2>().dot(v.head<2>().normalized()), 1.0, 1e-12);
          EXPECT_TRUE(aff::in_region(h.tsr, X_SE));
        }
      }
      EXPECT_FALSE(aff::in_region(h.tsr, h.tsr.X_SW))  // the axis: no longer in the region
          << "the TCP on the axis";
    }
  }
  EXPECT_EQ(plane_tsrs, 4);  // both hands, both feet
  EXPECT_EQ(rail_tsrs, 2);   // both hands
}

TEST(AffordanceHypotheses, HoldIsRatedWhereThePalmWouldBe) {
  const auto robot = afford::robot::Robot::load(kRobot);
  // A horizontal rail along y at (0.35, -0.3, 1.0); the one reached cell holds a palm on its
  // surface from the front-below (the TCP 2 cm from the axis), y_eef along -y: only the flipped
  // region reaches it.
  const auto rail = cylinder(0.02, 1.4);
  const aff::HypothesisGenerator probe(aff::RuleSet::load(kRules), robot.description, nullptr);
  aff::Tsr want;
  for (const auto& h : probe.generate({rail}, Eigen::Isometry3d::Identity()))
    if (h.end_effector == "right_hand") want = h.tsr;
  want.X_SW = want.X_SW * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  // One of the ring's samples: its 19th ring (5 cm apart from -0.7 m), the 11th of 24 angles (the
  // coarse map's orientation bins halved).
  const Eigen::Isometry3d X_SE =
      want.X_SW * Eigen::Translation3d(0, 0, -0.7 + 18.5 * 0.05) *
      Eigen::AngleAxisd(10 * 2 * std::numbers::pi / 24, Eigen::Vector3d::UnitZ()) * want.T_we;
  const auto store = std::make_shared<reach::MapStore>(
      std::vector<std::string>{map_with_cells({{X_SE, 0.7}}, "ring")});
  const aff::HypothesisGenerator gen(aff::RuleSet::load(kRules), robot.description, store);
  int holds = 0;
  for (const auto& h : gen.generate({rail}, Eigen::Isometry3d::Identity())) {
    if (h.end_effector != "right_hand") continue;
    ++holds;
    EXPECT_NEAR(h.best_stability, 0.7, 0.003);
    EXPECT_TRUE(h.reachable);
    EXPECT_LT((h.tsr.X_SW.linear().col(2) + rail.axis_S).norm(), 1e-9) << "the flipped axis";
    ASSERT_EQ(h.best.size(), 1u);
    EXPECT_TRUE(aff::in_region(h.tsr, h.best[0].X_SE));
    const Eigen::Vector3d v = h.tsr.X_SW.inverse() * h.best[0].X_SE.translation();
    EXPECT_NEAR(v.head<2>().norm(), 0.02, 1e-9) << "the TCP on the rail's surface";
    EXPECT_EQ(reach::Grid(reach::coarse_options("right_hand").grid).index(h.best[0].X_SE),
              reach::Grid(reach::coarse_options("right_hand").grid).index(X_SE));
  }
  EXPECT_EQ(holds, 1);
}

TEST(AffordanceHypotheses, BestPosesPerPrimitiveAreSpread) {
  const auto robot = afford::robot::Robot::load(kRobot);
  // A 0.19 m table top (area 0.036 m^2: support and grasp both apply), every cell above it reached
  // with the palm down, the quality rising with x and y.
  auto top = plane(0.0, 0.036, {0.3, -0.2, 0.8}, 0.6);
  std::vector<std::pair<Eigen::Isometry3d, double>> cells;
  for (double x = 0.0; x <= 0.6; x += 0.02) {
    for (double y = -0.5; y <= 0.1; y += 0.02) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = Eigen::Vector3d(x, y, 0.8);
      cells.emplace_back(X, 0.3 + 0.5 * (x + y + 0.5) / 1.2);
    }
  }
  const auto store =
      std::make_shared<reach::MapStore>(std::vector<std::string>{map_with_cells(cells, "spread")});
  aff::HypothesisOptions o;
  o.min_pose_distance_m = 0.15;
  const aff::HypothesisGenerator gen(aff::RuleSet::load(kRules), robot.description, store, o);
  const reach::Grid grid(reach::coarse_options("right_hand").grid);
  std::vector<Eigen::Vector3d> poses;
  std::vector<int64_t> cells_used;
  std::set<std::string> affordances;
  for (const auto& h : gen.generate({top}, Eigen::Isometry3d::Identity())) {
    if (h.end_effector != "right_hand") continue;
    affordances.insert(h.affordance);
    for (const auto& b : h.best) {
      poses.push_back(b.X_SE.translation());
      cells_used.push_back(grid.position_index(b.X_SE.translation()));
    }
  }
  EXPECT_EQ(affordances, (std::set<std::string>{"grasp", "support"}));
  // The same k best poses for both hypotheses (both regions hold them), k = 6 in all ...
  ASSERT_EQ(poses.size(), 12u);
  std::set<std::pair<double, double>> distinct;
  for (const auto& p : poses) distinct.insert({p.x(), p.y()});
  EXPECT_EQ(distinct.size(), 6u);
  // ... spread: never two in one cell, every two at least 0.15 m apart.
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (std::size_t j = 0; j < poses.size(); ++j) {
      if (poses[i] == poses[j]) continue;
      EXPECT_NE(cells_used[i], cells_used[j]);
      EXPECT_GE((poses[i] - poses[j]).norm(), 0.15 - 1e-9);
    }
  }
}

}  // namespace
