// Issue 18, point 1: the sensor's pose comes from the robot's kinematics. The simulated robot pans
// and tilts its neck (a trajectory) in front of the staircase while its head camera takes a cloud
// every 0.5 s, stamped with the robot state's time, as afford-sim-camera's mount does. Each cloud
// is segmented, and its treads brought into the world with X_WC = X_WS * X_SC looked up at the
// cloud's stamp in a RobotTracker fed with the robot's 100 Hz states: every tread's plane stays
// within 1 cm and 1 deg across the views. The control: looked up 0.3 s off, the same planes move by
// a measurable error. Virtual time throughout (RobotSim::step), so the figures do not depend on the
// machine's load.
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include <afford/memory/memory.hpp>
#include <afford/perception/outline.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/perception/sim_view.hpp>
#include <afford/robot/robot_tracker.hpp>
#include <afford/robot/stance.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/raycast.hpp>
#include <afford/sim/robot_sim.hpp>
#include <afford/sim/scene.hpp>

namespace {

namespace per = afford::perception;
namespace rb = afford::robot;
namespace sim = afford::sim;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int64_t kStatePeriodNs = 10'000'000;  // afford-sim-robot's 100 Hz
constexpr int kStatesPerView = 50;              // a cloud every 0.5 s
constexpr int kViews = 7;
// The tread tops of components/sim/scenes/staircase.yaml (m): for naming what was seen only.
constexpr double kTreads[] = {0.17, 0.34, 0.51, 0.68};

struct Cloud {
  int64_t t_ns;
  per::Cloud cloud;
  Eigen::Vector3d up_C;
};

// A horizontal plane of one view in the world: its unit normal and height, and which tread.
struct Tread {
  Eigen::Vector3d n_W;
  double z_m;
  int index;
};

// The robot at (-0.1, -0.05) facing the stairs; the neck from (yaw -0.25, pitch 0.4) to (0.25,
// 0.8) in 4 s: 0.125 rad/s of pan, 0.1 rad/s of tilt (0.3 s of stamp error: 1.7 deg of tilt).
struct Scan {
  std::shared_ptr<const rb::Robot> robot =
      std::make_shared<const rb::Robot>(rb::Robot::load(rb::bundled_robot_path()));
  sim::Scene scene = sim::Scene::load(std::string(AFFORD_SCENES_DIR) + "/staircase.yaml");
  rb::RobotTracker tracker{robot};
  std::vector<Cloud> clouds;

  Scan() {
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.translation() = Eigen::Vector3d(-0.1, -0.05, 0);
    sim::RobotSim robot_sim(*robot, X_WS);
    const auto& m = robot->model;
    const int yaw = m.joint_index("neck_yaw"), pitch = m.joint_index("neck_pitch");
    Eigen::VectorXd q = robot->description.rest_posture;
    q[yaw] = -0.25;
    q[pitch] = 0.4;
    robot_sim.set_q(q);
    Eigen::VectorXd q_end = q;
    q_end[yaw] = 0.25;
    q_end[pitch] = 0.8;
    robot_sim.follow({{q, 0.0}, {q_end, 4.0}});
    const sim::RayCaster caster(scene);
    const sim::Camera camera({}, {});
    rb::RobotData data(m);
    const rb::Root root = rb::stance_root(*robot, X_WS);
    const int head_camera = m.link_index("head_camera");
    for (int k = 0; k <= kViews * kStatesPerView; ++k) {
      robot_sim.step(kStatePeriodNs * 1e-9);
      const int64_t t = (k + 1) * kStatePeriodNs;
      tracker.add({t, robot_sim.X_WS(), robot_sim.q()});
      if (k == 0 || k % kStatesPerView != 0) continue;
      rb::forward_kinematics(m, data, robot_sim.q(), root);
      const Eigen::Isometry3d X_WC = rb::frame_pose(m, data, head_camera);
      const auto frame = camera.render(caster, X_WC, /*seed=*/static_cast<uint64_t>(k));
      clouds.push_back({t, per::to_cloud(frame, "head_camera"), per::up_in_camera(scene, X_WC)});
    }
  }

  // The treads of every view, by tread, with X_WC looked up at the stamp + offset.
  std::map<int, std::vector<Tread>> treads(int64_t offset_ns) const {
    per::Segmenter segmenter(per::SegmentationParams{});
    std::map<int, std::vector<Tread>> out;
    for (const auto& c : clouds) {
      const auto at = tracker.at(c.t_ns + offset_ns, "head_camera");
      EXPECT_TRUE(at.has_value());
      if (!at) continue;
      const Eigen::Isometry3d X_WC = at->X_WF();
      for (const auto& p : segmenter.segment(c.cloud, c.up_C).primitives) {
        if (p.type != per::PrimitiveType::plane) continue;
        const Eigen::Vector3d n_W = X_WC.linear() * p.normal_S.normalized();
        if (n_W.z() < std::cos(10 * kDeg)) continue;  // not horizontal
        const double z = (X_WC * p.centroid_S).z();
        for (int i = 0; i < 4; ++i)
          if (std::abs(z - kTreads[i]) < 0.05) out[i].push_back({n_W, z, i});
      }
    }
    return out;
  }
};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

// The largest spread of a tread across the views: height (m) and normal angle (rad).
std::pair<double, double> worst_spread(const std::map<int, std::vector<Tread>>& treads) {
  double dz = 0, angle = 0;
  for (const auto& [i, seen] : treads)
    for (const auto& a : seen)
      for (const auto& b : seen) {
        dz = std::max(dz, std::abs(a.z_m - b.z_m));
        angle = std::max(angle, angle_between(a.n_W, b.n_W));
      }
  return {dz, angle};
}

// The largest error against the scene: height (m) and tilt from the vertical (rad). A stamp
// error that is the same in every view (a constant neck speed) moves every view alike, so the
// spread alone would not show it.
std::pair<double, double> worst_error(const std::map<int, std::vector<Tread>>& treads) {
  double dz = 0, angle = 0;
  for (const auto& [i, seen] : treads)
    for (const auto& t : seen) {
      dz = std::max(dz, std::abs(t.z_m - kTreads[t.index]));
      angle = std::max(angle, angle_between(t.n_W, Eigen::Vector3d::UnitZ()));
    }
  return {dz, angle};
}

TEST(HeadScan, TreadsStayPutAcrossViewsWhenPlacedAtTheirStamps) {
  const Scan scan;
  ASSERT_EQ(scan.clouds.size(), static_cast<size_t>(kViews));
  const auto at_stamp = scan.treads(0);
  size_t seen_twice = 0;
  for (const auto& [i, seen] : at_stamp) {
    std::printf("tread %d (%.2f m): seen in %zu views\n", i + 1, kTreads[i], seen.size());
    seen_twice += seen.size() >= 2;
  }
  ASSERT_GE(seen_twice, 2u) << "the scan should see at least two treads in several views";
  const auto [dz, angle] = worst_spread(at_stamp);
  const auto [ez, eangle] = worst_error(at_stamp);
  std::printf("at the stamps: spread across views %.1f mm, %.2f deg; error %.1f mm, %.2f deg\n",
              dz * 1e3, angle / kDeg, ez * 1e3, eangle / kDeg);
  EXPECT_LE(dz, 0.01);
  EXPECT_LE(angle, 1.0 * kDeg);
  EXPECT_LE(ez, 0.01);
  EXPECT_LE(eangle, 1.0 * kDeg);

  // The control: 0.3 s off, the head was 1.7 deg of tilt and 2.1 deg of pan elsewhere.
  const auto off = scan.treads(-300'000'000);
  const auto [dz_off, angle_off] = worst_spread(off);
  const auto [ez_off, eangle_off] = worst_error(off);
  std::printf("0.3 s off: spread across views %.1f mm, %.2f deg; error %.1f mm, %.2f deg\n",
              dz_off * 1e3, angle_off / kDeg, ez_off * 1e3, eangle_off / kDeg);
  EXPECT_GT(eangle_off, 1.0 * kDeg) << "a 0.3 s stamp error must show as tilted treads";
  EXPECT_GT(ez_off, 0.01) << "and as treads at the wrong height";
}

// Issue 18, point 2: the same scan into the affordance memory. Every tread becomes one entry whose
// id stays across the views it is seen in, at its height within 1 cm and level within 1 deg; the
// memory's entries are as many as the distinct surfaces, not the sum over the views.
TEST(HeadScan, TheMemoryKeepsOneEntryPerTreadAcrossTheViews) {
  const Scan scan;
  afford::memory::AffordanceMemory memory;
  per::Segmenter segmenter(per::SegmentationParams{});
  std::map<int, std::set<uint32_t>> ids_of_tread;
  std::map<int, int> views_of_tread;
  size_t primitives_seen = 0;
  for (const auto& c : scan.clouds) {
    const auto at = scan.tracker.at(c.t_ns, "head_camera");
    ASSERT_TRUE(at.has_value());
    afford::memory::Frame f;
    f.stamp_s = c.t_ns * 1e-9;
    f.X_WS = at->X_WS;
    f.X_SC = at->X_SF;
    f.primitives_C = segmenter.segment(c.cloud, c.up_C).primitives;
    primitives_seen += f.primitives_C.size();
    const auto report = memory.update(f);
    for (const auto& p : f.primitives_C) {
      const auto p_W = per::expressed_in(p, at->X_WF());
      if (p.type != per::PrimitiveType::plane || p_W.normal_S.z() < std::cos(10 * kDeg)) continue;
      for (int i = 0; i < 4; ++i)
        if (std::abs(p_W.centroid_S.z() - kTreads[i]) < 0.05) {
          ids_of_tread[i].insert(report.primitive_ids.at(p.id));
          ++views_of_tread[i];
        }
    }
  }
  ASSERT_GE(ids_of_tread.size(), 2u);
  for (const auto& [i, ids] : ids_of_tread) {
    std::printf("tread %d: %d sightings, memory ids:", i + 1, views_of_tread[i]);
    for (const auto id : ids) std::printf(" %u", id);
    std::printf("\n");
    EXPECT_EQ(ids.size(), 1u) << "tread " << i + 1 << " should keep one id across the views";
    const auto* e = memory.primitive(*ids.begin());
    ASSERT_NE(e, nullptr) << "tread " << i + 1 << " was forgotten";
    EXPECT_EQ(e->observations, views_of_tread[i]);
    EXPECT_NEAR(e->p_W.centroid_S.z(), kTreads[i], 0.01);
    EXPECT_LE(std::acos(std::min(1.0, e->p_W.normal_S.z())), 1.0 * kDeg);
  }
  std::printf("%zu primitives over %zu views -> %zu memory entries\n", primitives_seen,
              scan.clouds.size(), memory.primitives().size());
  EXPECT_LT(memory.primitives().size(), primitives_seen / 2);
}

TEST(HeadScan, NoStateNearTheStampIsSaidSo) {
  const Scan scan;
  std::string why;
  EXPECT_FALSE(scan.tracker.at(scan.tracker.newest_ns() + 1'000'000'000, "head_camera", &why));
  EXPECT_NE(why.find("newer than the newest robot state"), std::string::npos) << why;
  EXPECT_FALSE(scan.tracker.at(scan.tracker.newest_ns(), "no_such_link", &why));
  EXPECT_NE(why.find("no_such_link"), std::string::npos) << why;
}

}  // namespace
