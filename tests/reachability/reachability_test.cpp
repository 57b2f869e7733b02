// Reachability maps: grid round trips, generation consistent with FK, reproducibility across thread
// counts, resume, merge order independence, fusion (Eq. 3), Eq. 5 on known content, bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <afford/reachability/generator.hpp>
#include <afford/reachability/query.hpp>
#include <afford/reachability/slice.hpp>
#include <afford/robot/collision.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/manipulability.hpp>
#include <afford/robot/stability.hpp>
#include <afford/robot/stance.hpp>

#include "test_support.hpp"

namespace {

using namespace afford::reachability;
namespace robot = afford::robot;

const std::string kRobot = AFFORD_ROBOT_MODELS_DIR "/armar4_like/armar4_like.yaml";

GridSpec small_grid() {
  GridSpec g;
  g.min_m = {-0.4, -1.0, 0.4};
  g.max_m = {0.8, 0.4, 1.6};
  g.cell_m = 0.1;
  g.dir_per_face = 3;
  g.twist_bins = 6;
  return g;
}

const robot::Robot& bundled() {
  static const robot::Robot r = robot::Robot::load(kRobot);
  return r;
}

GenerationOptions options(uint64_t samples, int threads = 1) {
  GenerationOptions o;
  o.grid = small_grid();
  o.samples = samples;
  o.threads = threads;
  o.seed = 7;
  return o;
}

std::string tmp(const std::string& name) {
  return "/tmp/afford-reach-test-" + std::to_string(::getpid()) + "-" + name;
}

TEST(Grid, EveryCellCentreMapsBackToItsCell) {
  const Grid g(small_grid());
  for (int o = 0; o < g.orientation_cells(); ++o) {
    const Eigen::Matrix3d R = g.orientation_center(o);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_EQ(g.orientation_index(R), o);
  }
  std::mt19937 rng(1);
  for (int t = 0; t < 1000; ++t) {
    const uint64_t i = std::uniform_int_distribution<uint64_t>(0, g.size() - 1)(rng);
    EXPECT_EQ(static_cast<uint64_t>(g.index(g.cell_center(i))), i);
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(5, 0, 0);
  EXPECT_EQ(g.index(X), -1);
  X.translation() = Eigen::Vector3d(std::nan(""), 0, 1);
  EXPECT_EQ(g.index(X), -1);
}

TEST(Grid, OrientationCellsAreAtMostTheirNominalWidth) {
  // Random rotations: the angle to their cell's centre stays within a cell's half-diagonal.
  GridSpec s = small_grid();
  s.dir_per_face = 5;
  s.twist_bins = 18;
  const Grid g(s);
  std::mt19937 rng(2);
  std::normal_distribution<double> n;
  double worst = 0;
  for (int t = 0; t < 20000; ++t) {
    const Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const Eigen::Matrix3d C = g.orientation_center(g.orientation_index(R));
    worst = std::max(worst, Eigen::AngleAxisd(C.transpose() * R).angle());
  }
  // 18-degree direction cells (half-diagonal 12.7 deg) and 20-degree twists (half 10 deg).
  EXPECT_LT(worst * 180 / M_PI, 12.7 + 10 + 1);
}

TEST(Generation, EveryStoredCellIsConsistentWithFk) {
  const Generator gen(bundled(), options(20000));
  ReachabilityMap map = gen.make_map();
  gen.run(map);
  ASSERT_GT(map.filled(), 100u);
  const auto& m = bundled().model;
  const auto& d = bundled().description;
  robot::RobotData data(m);
  const auto& lf = d.end_effector("left_foot");
  const auto& rf = d.end_effector("right_foot");
  const auto& hand = d.end_effector("right_hand");
  Eigen::Isometry3d X_SL = Eigen::Isometry3d::Identity();
  X_SL.translation() = Eigen::Vector3d(0, 0.1, 0);
  std::vector<uint8_t> expect(map.cells().size(), 0);
  int checked = 0;
  for (uint64_t i = 0; i < 20000; ++i) {
    const auto s = gen.sample(i);
    if (!s.valid || s.quality <= 0) continue;
    // Independently: FK with the left sole at its stance pose puts the right sole at its own
    // stance pose and the hand in the recorded cell.
    robot::forward_kinematics(m, data, s.q, robot::Root{lf.link, X_SL * lf.X_LE.inverse()});
    const Eigen::Isometry3d X_SR = robot::frame_pose(m, data, rf.link) * rf.X_LE;
    EXPECT_LT((X_SR.translation() - Eigen::Vector3d(0, -0.1, 0)).norm(), 1e-6);
    EXPECT_LT(Eigen::AngleAxisd(X_SR.linear()).angle(), 1e-5);
    const Eigen::Isometry3d X_SH = robot::frame_pose(m, data, hand.link) * hand.X_LE;
    EXPECT_EQ(map.grid().index(X_SH), s.cell);
    for (int j = 0; j < m.dof(); ++j) {
      const auto& l = m.limits()[static_cast<std::size_t>(j)];
      EXPECT_GE(s.q[j], l.lower - 1e-12);
      EXPECT_LE(s.q[j], l.upper + 1e-12);
    }
    if (s.cell >= 0) {
      auto& e = expect[static_cast<std::size_t>(s.cell)];
      e = std::max(e, ReachabilityMap::quantize(s.quality));
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_EQ(map.cells(), expect);  // the map is exactly the max over its samples (Eq. 1)
}

TEST(Generation, ManipulabilityMapHoldsRef19OfEverySample) {
  // An M map (--kind manipulability): every stored cell is the maximum of ref. 19's measure over
  // its samples, recomputed here from FK: the whole-body Jacobian of the TCP, directional limit
  // penalties, the right arm's distance to the rest of the body.
  GenerationOptions o = options(8000, 2);
  o.kind = QualityKind::manipulability;
  const Generator gen(bundled(), o);
  ReachabilityMap map = gen.make_map();
  gen.run(map);
  const auto& m = bundled().model;
  const auto& d = bundled().description;
  const auto& lf = d.end_effector("left_foot");
  const auto& hand = d.end_effector("right_hand");
  const robot::SelfCollision sc(m, d);
  const auto arm = robot::limb_of(m, hand.link);
  std::vector<int> joints;
  for (int j = 0; j < m.dof(); ++j) joints.push_back(j);
  Eigen::Isometry3d X_SL = Eigen::Isometry3d::Identity();
  X_SL.translation() = Eigen::Vector3d(0, 0.1, 0);
  robot::RobotData data(m);
  std::vector<uint8_t> expect(map.cells().size(), 0);
  double lo = 1, hi = 0;
  for (uint64_t i = 0; i < 8000; ++i) {
    const auto s = gen.sample(i);
    if (!s.valid || s.quality <= 0 || s.cell < 0) continue;
    robot::forward_kinematics(m, data, s.q, robot::Root{lf.link, X_SL * lf.X_LE.inverse()});
    robot::Jacobian6 J;
    robot::frame_jacobian(m, data, hand.link, J, hand.X_LE.translation());
    const double q =
        robot::extended_manipulability(J, robot::joint_limit_penalties(m.limits(), s.q, joints),
                                       sc.limb_distance(m, data, arm, 0.23));
    EXPECT_NEAR(s.quality, q, 1e-12);
    lo = std::min(lo, q);
    hi = std::max(hi, q);
    auto& e = expect[static_cast<std::size_t>(s.cell)];
    e = std::max(e, ReachabilityMap::quantize(s.quality));
  }
  EXPECT_EQ(map.cells(), expect);
  EXPECT_GT(map.filled(), 50u);
  EXPECT_LT(lo, hi);
  EXPECT_LE(hi, 1.0);
  EXPECT_EQ(map.header().kind, QualityKind::manipulability);
}

TEST(Generation, SameMapForAnyThreadCountAndAcrossResume) {
  const Generator one(bundled(), options(30000, 1));
  ReachabilityMap a = one.make_map();
  one.run(a);
  const Generator two(bundled(), options(30000, 2));
  ReachabilityMap b = two.make_map();
  two.run(b);
  EXPECT_EQ(a.cells(), b.cells());
  // Stop at 10000, save, load, resume to 30000: the same map.
  const Generator part(bundled(), options(10000, 2));
  ReachabilityMap c = part.make_map();
  part.run(c);
  EXPECT_EQ(c.header().samples, 10000u);
  const std::string f = tmp("resume.afrm");
  c.save(f);
  ReachabilityMap d = ReachabilityMap::load(f);
  two.run(d);
  EXPECT_EQ(d.header().samples, 30000u);
  EXPECT_EQ(d.cells(), a.cells());
  std::remove(f.c_str());
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Generation, PartsOfOneSeedMergeToTheWholeMapBitForBit) {
  const GenerationOptions whole = options(30000, 2);
  const Generator one(bundled(), whole);
  ReachabilityMap a = one.make_map();
  one.run(a);
  // Three processes (here: one after the other, with different thread counts), merged in another
  // order.
  std::vector<ReachabilityMap> parts;
  for (uint64_t k = 0; k < 3; ++k) {
    GenerationOptions o = part_options(whole, k, 3);
    o.threads = static_cast<int>(k) + 1;
    EXPECT_EQ(o.first_sample, 10000 * k);
    const Generator g(bundled(), o);
    parts.push_back(g.make_map());
    g.run(parts.back());
  }
  ReachabilityMap m = parts[2];
  m.merge(parts[0]);
  EXPECT_EQ(m.header().ranges.size(), 2u) << "a gap until the middle part comes";
  m.merge(parts[1]);
  EXPECT_EQ(m.cells(), a.cells());
  EXPECT_EQ(m.header().ranges, (std::vector<SampleRange>{{0, 30000}}));
  const std::string fa = tmp("whole.afrm"), fm = tmp("merged.afrm");
  a.save(fa);
  m.save(fm);
  EXPECT_EQ(file_bytes(fa), file_bytes(fm)) << "bit for bit";
  // A sample counted twice is refused, and the map keeps what it had.
  ReachabilityMap again = parts[0];
  again.merge(parts[1]);
  const auto before = again.cells();
  try {
    again.merge(parts[0]);
    ADD_FAILURE() << "overlapping parts merged";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
  EXPECT_EQ(again.cells(), before);
  EXPECT_EQ(again.header().samples, 20000u);
  EXPECT_THROW(a.merge(parts[1]), MapError);
  // A merge with a gap cannot be resumed (its samples are not one generator's range); one that
  // holds [0, 20000) can, and resuming it to 30000 is the whole map again.
  ReachabilityMap gap = parts[0];
  gap.merge(parts[2]);
  EXPECT_THROW(one.run(gap), MapError);
  one.run(again);
  EXPECT_EQ(again.cells(), a.cells());
  EXPECT_THROW(part_options(whole, 3, 3), std::invalid_argument);
  std::remove(fa.c_str());
  std::remove(fm.c_str());
}

TEST(Generation, StopFlagEndsEarlyWithContiguousSamples) {
  const Generator gen(bundled(), options(100'000'000, 2));
  ReachabilityMap m = gen.make_map();
  std::atomic<bool> stop{false};
  int reports = 0;
  const auto p = gen.run(
      m, &stop,
      [&](const Progress& pr) {
        if (++reports >= 2 || pr.samples > 20000) stop = true;
      },
      std::chrono::milliseconds(20));
  EXPECT_LT(p.samples, 100'000'000u);
  EXPECT_EQ(m.header().samples % 256, 0u);  // whole batches only: resuming continues exactly
  // Resuming the stopped map equals generating that many samples in one go.
  const Generator again(bundled(), options(m.header().samples + 5000, 1));
  ReachabilityMap fresh = again.make_map();
  again.run(fresh);
  again.run(m);
  EXPECT_EQ(m.cells(), fresh.cells());
}

// A foot's map stands on the other sole alone (either foot steps, issue 17): every stored sample's
// quality is Eq. 2 on the standing sole's polygon, its cell the stepping sole's.
void check_foot_map(const std::string& stepping, const std::string& standing,
                    const Eigen::Vector3d& p_S_standing, const Eigen::Vector3d& min_m,
                    const Eigen::Vector3d& max_m) {
  GenerationOptions o = options(20000);
  o.end_effector = stepping;
  o.grid.min_m = min_m;
  o.grid.max_m = max_m;
  const Generator gen(bundled(), o);
  ReachabilityMap map = gen.make_map();
  gen.run(map);
  EXPECT_GT(map.filled(), 20u) << stepping;
  const auto& m = bundled().model;
  const auto& stand = bundled().description.end_effector(standing);
  const auto& step = bundled().description.end_effector(stepping);
  robot::RobotData data(m);
  Eigen::Isometry3d X_S = Eigen::Isometry3d::Identity();
  X_S.translation() = p_S_standing;
  std::vector<Eigen::Vector3d> sole;
  for (const auto& c : stand.contacts_E) sole.push_back(X_S * c);
  const auto polygon = robot::support_polygon(sole);
  int stored = 0;
  for (uint64_t i = 0; i < 20000; ++i) {
    const auto s = gen.sample(i);
    if (!s.valid || s.quality <= 0) continue;
    robot::forward_kinematics(m, data, s.q, robot::Root{stand.link, X_S * stand.X_LE.inverse()});
    EXPECT_NEAR(robot::stability_index(polygon, robot::center_of_mass(m, data).head<2>()),
                s.quality, 1e-12);
    EXPECT_EQ(map.grid().index(robot::frame_pose(m, data, step.link) * step.X_LE), s.cell);
    ++stored;
  }
  EXPECT_GT(stored, 20) << stepping;
}

TEST(Generation, FootMapsStandOnTheOtherSoleAlone) {
  check_foot_map("right_foot", "left_foot", {0, 0.1, 0}, {-0.6, -0.8, 0.0}, {0.6, 0.4, 0.8});
  check_foot_map("left_foot", "right_foot", {0, -0.1, 0}, {-0.6, -0.4, 0.0}, {0.6, 0.8, 0.8});
}

TEST(Merge, OrderIndependentAndAssociative) {
  std::vector<ReachabilityMap> maps;
  for (uint64_t seed : {1, 2, 3}) {
    GenerationOptions o = options(8000);
    o.seed = seed;
    const Generator g(bundled(), o);
    maps.push_back(g.make_map());
    g.run(maps.back());
  }
  ReachabilityMap ab_c = maps[0];
  ab_c.merge(maps[1]);
  ab_c.merge(maps[2]);
  ReachabilityMap c_ba = maps[2];
  c_ba.merge(maps[1]);
  c_ba.merge(maps[0]);
  ReachabilityMap bc = maps[1];
  bc.merge(maps[2]);
  ReachabilityMap a_bc = maps[0];
  a_bc.merge(bc);
  EXPECT_EQ(ab_c.cells(), c_ba.cells());
  EXPECT_EQ(ab_c.cells(), a_bc.cells());
  EXPECT_EQ(ab_c.header().samples, 24000u);
  for (std::size_t i = 0; i < ab_c.cells().size(); ++i) {
    ASSERT_EQ(ab_c.cells()[i],
              std::max({maps[0].cells()[i], maps[1].cells()[i], maps[2].cells()[i]}));
  }
  GenerationOptions other = options(100);
  other.end_effector = "left_hand";
  const Generator g(bundled(), other);
  EXPECT_THROW(ab_c.merge(g.make_map()), MapError);
}

ReachabilityMap hand_made(QualityKind kind) {
  MapHeader h;
  h.robot_name = "test";
  h.end_effector = "hand";
  h.kind = kind;
  h.grid = small_grid();
  return ReachabilityMap(h);
}

TEST(Fusion, ProductWeightedMinOnHandMadeMaps) {
  ReachabilityMap s = hand_made(QualityKind::stability), m = hand_made(QualityKind::manipulability);
  s.cells()[10] = 255;  // 1.0
  m.cells()[10] = 128;  // 0.502
  s.cells()[11] = 51;   // 0.2
  m.cells()[11] = 204;  // 0.8
  s.cells()[12] = 200;  // reached only in S
  const auto p = fuse_product({&s, &m});
  EXPECT_EQ(p.header().kind, QualityKind::fused_product);
  EXPECT_EQ(p.cells()[10], 128);
  EXPECT_EQ(p.cells()[11], ReachabilityMap::quantize(0.2 * 0.8));
  EXPECT_EQ(p.cells()[12], 0);  // Eq. 3: 0 in any map gives 0
  const auto w = fuse_weighted({&s, &m}, {3, 1});
  EXPECT_EQ(w.cells()[11], ReachabilityMap::quantize(0.75 * 0.2 + 0.25 * 0.8));
  EXPECT_EQ(w.cells()[12], 0);
  const auto mn = fuse_min({&s, &m});
  EXPECT_EQ(mn.cells()[11], 51);
  EXPECT_THROW(fuse_weighted({&s, &m}, {1}), MapError);
  EXPECT_THROW(fuse_weighted({&s, &m}, {0, 0}), MapError);
}

TEST(Queries, Eq5OnAMapWithKnownContent) {
  ReachabilityMap map = hand_made(QualityKind::stability);
  const Grid& g = map.grid();
  const Eigen::Vector3d p(0.25, -0.35, 1.05);
  // z_eef up, any twist: one direction cell, every twist bin.
  const OrientationSet up(g, AxisAlignment{2, Eigen::Vector3d::UnitZ()});
  EXPECT_EQ(up.cells().size(), static_cast<std::size_t>(g.spec().twist_bins));
  EXPECT_EQ(best_quality(map, p, up), 0.0);
  // Fill one of those cells and one cell the set does not contain.
  const int64_t pi = g.position_index(p);
  const auto at = [&](int o) {
    return static_cast<std::size_t>(pi) * static_cast<std::size_t>(g.orientation_cells()) +
           static_cast<std::size_t>(o);
  };
  map.cells()[at(up.cells()[2])] = 100;
  Eigen::Matrix3d down = Eigen::Matrix3d::Identity();
  down.col(1) *= -1;
  down.col(2) *= -1;
  map.cells()[at(g.orientation_index(down))] = 250;
  int best = -1;
  EXPECT_DOUBLE_EQ(best_quality(map, p, up, &best), 100 / 255.0);
  EXPECT_EQ(best, 2);
  const OrientationSet facing_down(g, AxisAlignment{2, -Eigen::Vector3d::UnitZ()});
  EXPECT_DOUBLE_EQ(best_quality(map, p, facing_down), 250 / 255.0);
  // Another position: nothing there.
  EXPECT_EQ(best_quality(map, p + Eigen::Vector3d(0.1, 0, 0), up), 0.0);
  // Eq. 6 over points, and the best-k poses.
  const std::vector<Eigen::Vector3d> pts{p + Eigen::Vector3d(0.1, 0, 0), p,
                                         Eigen::Vector3d(9, 9, 9)};
  const auto qs = best_qualities(map, pts, up);
  EXPECT_EQ(qs, (std::vector<double>{0.0, 100 / 255.0, 0.0}));
  const auto poses = best_poses(map, pts, up, 6);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].point, 1);
  EXPECT_LT((poses[0].X_SE.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  // y_eef along a horizontal handrail direction: a full circle of orientations.
  const OrientationSet rail(g, AxisAlignment{1, Eigen::Vector3d(1, 1, 0)});
  for (const auto& R : rail.rotations())
    EXPECT_LT((R.col(1) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 1e-9);
  EXPECT_GE(rail.cells().size(), 6u);
  EXPECT_THROW(OrientationSet(g, AxisAlignment{3, Eigen::Vector3d::UnitZ()}),
               std::invalid_argument);
  EXPECT_THROW(OrientationSet(g, AxisAlignment{0, Eigen::Vector3d::Zero()}), std::invalid_argument);
}

TEST(Queries, PoseSelectionIsSpreadOverCellsAndDistance) {
  const Grid g(coarse_options("right_hand").grid);  // 10 cm cells from (-0.6, -1.0, 0)
  const auto at = [](double x, double q, int point) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x, 0.05, 1.05);
    return PoseCandidate{X, q, point};
  };
  // Three cells along x (0.0-0.1, 0.1-0.2, 0.2-0.3), the best candidates all in the first one.
  const std::vector<PoseCandidate> c = {at(0.01, 0.9, 0), at(0.05, 0.9, 1), at(0.09, 0.8, 2),
                                        at(0.11, 0.7, 3), at(0.15, 0.6, 4), at(0.25, 0.5, 5),
                                        at(0.26, 0.0, 6)};
  const auto points = [](const std::vector<PoseCandidate>& s) {
    std::vector<int> out;
    for (const auto& p : s) out.push_back(p.point);
    return out;
  };
  // One per cell, the best of each (ties: the lower point), never an unreached one.
  EXPECT_EQ(points(select_spread(g, c, 6)), (std::vector<int>{0, 3, 5}));
  EXPECT_EQ(points(select_spread(g, c, 2)), (std::vector<int>{0, 3}));
  // 0.15 m apart: the second cell's best is 0.10 m from the first pick, its next one 0.14 m.
  EXPECT_EQ(points(select_spread(g, c, 6, 0.15)), (std::vector<int>{0, 5}));
  EXPECT_TRUE(select_spread(g, c, 0).empty());
}

TEST(Slice, HeatMapOfAKnownCell) {
  ReachabilityMap map = hand_made(QualityKind::stability);
  const Grid& g = map.grid();
  const Eigen::Vector3d p(0.25, -0.35, 1.05);
  const int64_t pi = g.position_index(p);
  map.cells()[static_cast<std::size_t>(pi) * static_cast<std::size_t>(g.orientation_cells()) + 7] =
      255;
  const auto img = render_slice(map, 'z', 1.05, nullptr, 4);
  EXPECT_EQ(img.cells_u, 12);
  EXPECT_EQ(img.cells_v, 14);
  EXPECT_EQ(img.width, 48);
  int reached = 0;
  for (double q : img.quality) reached += q > 0;
  EXPECT_EQ(reached, 1);
  // The cell (ix 6, iy 6) is at column 6 and, y pointing up, row 14 - 1 - 6 = 7; quality 1 is red.
  EXPECT_EQ(img.quality[7 * 12 + 6], 1.0);
  const std::size_t px = ((7 * 4 + 1) * 48 + 6 * 4 + 1) * 3;
  EXPECT_GT(img.rgb[px], 100);  // jet's top: dark red
  EXPECT_EQ(img.rgb[px + 1], 0);
  EXPECT_EQ(img.rgb[px + 2], 0);
  EXPECT_EQ(img.rgb[0], 230);  // unreached: grey
  // Through an orientation set that does not contain cell 7: nothing.
  const OrientationSet down(g, AxisAlignment{2, -Eigen::Vector3d::UnitZ()});
  const bool has7 = std::find(down.cells().begin(), down.cells().end(), 7) != down.cells().end();
  const auto img2 = render_slice(map, 'z', 1.05, &down, 1);
  EXPECT_EQ(img2.quality[7 * 12 + 6] > 0, has7);
  const std::string f = tmp("slice.png");
  write_png(f, img);
  std::ifstream in(f, std::ios::binary);
  char sig[8];
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::remove(f.c_str());
  EXPECT_THROW(render_slice(map, 'z', 5.0, nullptr, 4), std::invalid_argument);
  EXPECT_THROW(render_slice(map, 'w', 1.0, nullptr, 4), std::invalid_argument);

  // Framed as a figure: the heat map itself unchanged inside margins, a title, the colour bar's
  // red top and blue bottom, S's origin as a black cross at its metre position.
  const auto big = render_slice(map, 'z', 1.05, nullptr, 8);
  const auto a = annotation_of(map, 'z', 1.05, "test map: z = 1.05 m");
  EXPECT_EQ(a.u_label, "x (m)");
  EXPECT_EQ(a.v_label, "y (m)");
  ASSERT_TRUE(a.origin_uv_m.has_value()) << "a z slice shows where S's origin is below it";
  const auto fig = annotated(big, a);
  ASSERT_GT(fig.width, big.width + 100);
  ASSERT_GT(fig.height, big.height + 60);
  const int left = 64, top = 52;  // slice.cpp's kLeft, kTop
  const auto at = [&](const SliceImage& im, int x, int y) {
    return static_cast<std::size_t>((y * im.width + x) * 3);
  };
  int same = 0;
  for (int y = 0; y < big.height; y += 7)
    for (int x = 0; x < big.width; x += 7)
      same += std::equal(big.rgb.begin() + static_cast<std::ptrdiff_t>(at(big, x, y)),
                         big.rgb.begin() + static_cast<std::ptrdiff_t>(at(big, x, y) + 3),
                         fig.rgb.begin() + static_cast<std::ptrdiff_t>(at(fig, x + left, y + top)));
  int samples = 0;
  for (int y = 0; y < big.height; y += 7)
    for (int x = 0; x < big.width; x += 7) ++samples;
  // (The origin's cross covers a few of them.)
  EXPECT_GE(same, samples - 20) << "the heat map is inside the frame, unscaled";
  int dark_in_title = 0;
  for (int y = 0; y < top; ++y)
    for (int x = 0; x < fig.width; ++x) dark_in_title += fig.rgb[at(fig, x, y)] < 50;
  EXPECT_GT(dark_in_title, 50) << "title text";
  const int bar_x = left + big.width + 16 + 9;
  EXPECT_GT(fig.rgb[at(fig, bar_x, top + 1)], 100) << "q = 1 at the bar's top: red";
  EXPECT_GT(fig.rgb[at(fig, bar_x, top + big.height - 2) + 2], 100) << "q = 0 at the bottom: blue";
  const auto& spec = map.grid().spec();
  const int ox = left + static_cast<int>((0.0 - a.u_min_m) / (a.u_max_m - a.u_min_m) * big.width);
  const int oy =
      top + big.height - static_cast<int>((0.0 - a.v_min_m) / (a.v_max_m - a.v_min_m) * big.height);
  EXPECT_EQ(fig.rgb[at(fig, ox, oy)], 0) << "the origin's cross";
  EXPECT_LT(a.u_min_m, 0.0);
  EXPECT_NEAR(a.u_min_m, spec.min_m.x(), 1e-12);
}

TEST(Slice, TheSolesAreOutlined) {
  // The bundled robot's stance: two soles, each a closed convex outline from above, a segment on
  // the floor from the side; drawn black on the figure where they lie.
  const auto stance = robot::double_support_stance(bundled(), 0.2);
  const std::vector<std::vector<Eigen::Vector3d>> soles{stance.left_contacts_S,
                                                        stance.right_contacts_S};
  const auto top = footprint_uv(soles, 'z');
  ASSERT_EQ(top.size(), 2u);
  for (const auto& o : top) {
    ASSERT_GE(o.size(), 4u);
    EXPECT_EQ(o.front(), o.back()) << "closed";
  }
  double y_left = 0, y_right = 0;
  for (const auto& [x, y] : top[0]) y_left += y / static_cast<double>(top[0].size());
  for (const auto& [x, y] : top[1]) y_right += y / static_cast<double>(top[1].size());
  EXPECT_NEAR(y_left - y_right, 0.2, 0.01) << "the soles' centres, the stance width apart";
  const auto side = footprint_uv(soles, 'y');
  ASSERT_EQ(side.size(), 2u);
  ASSERT_EQ(side[0].size(), 2u);
  EXPECT_NEAR(side[0][0].second, 0.0, 1e-6) << "on the floor";
  EXPECT_GT(side[0][1].first - side[0][0].first, 0.1) << "a sole's length along x";

  ReachabilityMap map = hand_made(QualityKind::stability);
  const auto img = render_slice(map, 'z', 1.05, nullptr, 8);
  auto a = annotation_of(map, 'z', 1.05, "soles");
  const auto plain = annotated(img, a);
  a.footprint_uv_m = top;
  const auto fig = annotated(img, a);
  const int left = 64, top_px = 52;  // slice.cpp's kLeft, kTop
  const auto [u, v] = top[0][0];     // a corner of the left sole
  const int x = left + static_cast<int>((u - a.u_min_m) / (a.u_max_m - a.u_min_m) * img.width);
  const int y = top_px + img.height -
                static_cast<int>((v - a.v_min_m) / (a.v_max_m - a.v_min_m) * img.height);
  const auto px = static_cast<std::size_t>((y * fig.width + x) * 3);
  EXPECT_EQ(fig.rgb[px], 0) << "the sole's outline";
  EXPECT_NE(plain.rgb[px], 0) << "not there without it";
}

TEST(Storage, RoundTripAndEveryKindOfBadFile) {
  const Generator gen(bundled(), options(5000));
  ReachabilityMap m = gen.make_map();
  gen.run(m);
  const std::string f = tmp("good.afrm");
  m.save(f);
  const auto back = ReachabilityMap::load(f);
  EXPECT_EQ(back.cells(), m.cells());
  EXPECT_EQ(back.header().samples, 5000u);
  EXPECT_EQ(back.header().robot_name, "armar4_like");
  std::ifstream in(f, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto write = [&](const std::string& name, const std::vector<char>& b) {
    const std::string p = tmp(name);
    std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    return p;
  };
  using afford::testing::expect_throw_with;
  const auto truncated =
      write("truncated.afrm", std::vector<char>(bytes.begin(), bytes.end() - 100));
  expect_throw_with<MapError>([&] { ReachabilityMap::load(truncated); }, {truncated, "truncated"});
  auto flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;
  const auto corrupt = write("corrupt.afrm", flipped);
  expect_throw_with<MapError>([&] { ReachabilityMap::load(corrupt); }, {corrupt, "checksum"});
  const auto foreign =
      write("foreign.afrm", std::vector<char>{'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0, 0, 0,
                                              0,   0,   0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  expect_throw_with<MapError>([&] { ReachabilityMap::load(foreign); },
                              {foreign, "not an afford reachability map"});
  auto newer = bytes;
  newer[8] = 9;  // format version
  const auto version = write("version.afrm", newer);
  expect_throw_with<MapError>([&] { ReachabilityMap::load(version); }, {version, "version 9"});
  expect_throw_with<MapError>([&] { ReachabilityMap::load(tmp("missing.afrm")); }, {"cannot read"});
  // A map of another robot is refused when resuming (or using) it with this one.
  ReachabilityMap alien = m;
  alien.header().robot_name = "talos";
  expect_throw_with<MapError>([&] { gen.check_resumable(alien); }, {"'talos'", "armar4_like"});
  // Saving replaces atomically: the old file stays valid until the new one is complete.
  EXPECT_FALSE(std::filesystem::exists(f + ".tmp"));
  for (const auto& p : {f, truncated, corrupt, foreign, version}) std::remove(p.c_str());
}

}  // namespace
