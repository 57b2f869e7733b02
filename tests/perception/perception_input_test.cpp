// Bad input gets a clear error naming the problem and the segmenter goes on with the next frame;
// PCD/PLY round trips; parameters; the simulator's geometry and noise.
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include <afford/core/params.hpp>
#include <afford/perception/io.hpp>
#include <afford/perception/params.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/raycast.hpp>
#include <afford/sim/scene.hpp>

#include "scene_accuracy.hpp"
#include "test_support.hpp"

namespace {

namespace per = afford::perception;
namespace sim = afford::sim;
using afford::testing::expect_throw_with;
using afford::testing::write_temp_file;

const std::string kScenes = AFFORD_SCENES_DIR;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

per::Cloud staircase() {
  return afford::test::render_cloud(sim::Scene::load(kScenes + "/staircase.yaml"), "front_2m", 3);
}

TEST(PerceptionInput, BadCloudsAreClearErrorsAndTheNextFrameIsFine) {
  per::Segmenter seg;
  const Eigen::Vector3d up(0, -1, 0);
  per::Cloud empty;
  expect_throw_with<per::InputError>([&] { seg.segment(empty, up); }, {"empty point cloud"});
  per::Cloud nan;
  nan.width = 64;
  nan.height = 48;
  nan.points_S.assign(64 * 48, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  expect_throw_with<per::InputError>([&] { seg.segment(nan, up); }, {"no valid point", "3072"});
  per::Cloud zeros = nan;
  for (auto& p : zeros.points_S) p.setZero();
  expect_throw_with<per::InputError>([&] { seg.segment(zeros, up); }, {"no valid point"});
  per::Cloud mismatch = nan;
  mismatch.points_S.resize(100);
  expect_throw_with<per::InputError>([&] { seg.segment(mismatch, up); },
                                     {"does not match its size"});
  const per::Cloud good = staircase();
  expect_throw_with<per::InputError>([&] { seg.segment(good, Eigen::Vector3d::Zero()); }, {"zero"});
  expect_throw_with<per::InputError>([&] { seg.segment(good, Eigen::Vector3d(NAN, 0, 0)); },
                                     {"not finite"});
  // The same segmenter, after all those errors, segments a good frame.
  const auto r = seg.segment(good, -Eigen::Vector3d(0, 8.9978, 3.9084));
  EXPECT_GT(r.primitives.size(), 10u);
}

TEST(PerceptionInput, MalformedAndTruncatedFilesAreRefusedByName) {
  expect_throw_with<per::InputError>([] { per::load_cloud("/nonexistent/x.pcd"); },
                                     {"/nonexistent/x.pcd", "No such file"});
  expect_throw_with<per::InputError>([] { per::load_cloud(write_temp_file("", ".pcd")); },
                                     {"empty file"});
  expect_throw_with<per::InputError>(
      [] { per::load_cloud(write_temp_file("hello world\n", ".pcd")); }, {"not a PCD file"});
  expect_throw_with<per::InputError>([] { per::load_cloud(write_temp_file("x y z\n", ".xyz")); },
                                     {"unknown point cloud format"});
  expect_throw_with<per::InputError>(
      [] {
        per::load_cloud(
            write_temp_file("VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH "
                            "1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n",
                            ".pcd"));
      },
      {"no field 'x'"});
  expect_throw_with<per::InputError>(
      [] {
        per::load_cloud(
            write_temp_file("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                            "3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n",
                            ".pcd"));
      },
      {"truncated", "3 points has 1 data lines"});
  expect_throw_with<per::InputError>(
      [] { per::load_cloud(write_temp_file("not a ply\n", ".ply")); }, {"not a PLY file"});
}

TEST(PerceptionInput, RealFilesCutShortAreRefusedByName) {
  // Binary (Kinect v2 stairs) and binary_compressed (PCL's table scene).
  for (const std::string f : {"pointclouds/stairs_kinect2_0000_cloud.pcd",
                              "pointclouds/table_scene_mug_stereo_textured.pcd"}) {
    const auto path = afford::testing::test_data(f);
    if (!path) GTEST_SKIP() << "no test data";
    const std::string bytes = read_bytes(*path);
    ASSERT_GT(bytes.size(), 10000u);
    const std::string cut = write_temp_file(bytes.substr(0, bytes.size() / 2), ".pcd");
    expect_throw_with<per::InputError>([&] { per::load_cloud(cut); }, {cut, "truncated"});
  }
}

TEST(PerceptionInput, PcdAndPlyRoundTrip) {
  const per::Cloud c = staircase();
  const std::string pcd = write_temp_file("", ".pcd");
  per::save_pcd(c, pcd);
  const per::Cloud back = per::load_cloud(pcd);
  ASSERT_EQ(back.width, c.width);
  ASSERT_EQ(back.height, c.height);
  size_t same = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    same += (!per::valid(c.points_S[i]) && !per::valid(back.points_S[i])) ||
            c.points_S[i] == back.points_S[i];
  }
  EXPECT_EQ(same, c.size());
  // A small ASCII PLY: a 1 m x 1 m plane 2 m in front of the sensor, 41 x 41 points.
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 1681\nproperty float x\nproperty float y\nproperty "
      "float z\nend_header\n";
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j)
      ply += std::to_string(-0.5 + i * 0.025) + " " + std::to_string(-0.5 + j * 0.025) + " 2\n";
  }
  const per::Cloud plane = per::load_cloud(write_temp_file(ply, ".ply"));
  EXPECT_EQ(plane.size(), 1681u);
  per::Segmenter seg;
  const auto r = seg.segment(plane, Eigen::Vector3d(0, -1, 0));
  ASSERT_GE(r.primitives.size(), 1u);
  EXPECT_EQ(r.primitives[0].type, per::PrimitiveType::plane);
  EXPECT_NEAR(std::abs(r.primitives[0].normal_S.z()), 1.0, 1e-3);
  EXPECT_NEAR(r.primitives[0].offset_m, 2.0,
              0.01);  // normal toward the sensor (-z): -z . p + d = 0 at z = 2
  EXPECT_EQ(r.primitives[0].gravity, per::GravityRelation::vertical);
}

TEST(PerceptionInput, SegmentationParametersAreChecked) {
  auto p = afford::Parameters::load(
      "", {"segmentation.max_radius_m=0.005", "segmentation.min_radius_m=0.01"});
  expect_throw_with<afford::ParameterError>([&] { per::declare_segmentation_params(p); },
                                            {"max_radius_m"});
  auto q = afford::Parameters::load("", {"segmentation.cell_px=1"});
  expect_throw_with<afford::ParameterError>([&] { per::declare_segmentation_params(q); },
                                            {"cell_px"});
}

// At run time (afford param set) each change is checked against the other parameters and handed
// on as the whole new set; a refused one leaves the set as it was.
TEST(PerceptionInput, SegmentationParametersChangeAtRunTimeAsAWholeSet) {
  auto p = afford::Parameters::load("", {"segmentation.max_radius_m=0.2"});
  std::vector<per::SegmentationParams> sets;
  const auto start = per::declare_segmentation_params(
      p, [&](const per::SegmentationParams& s) { sets.push_back(s); });
  EXPECT_DOUBLE_EQ(start.max_radius_m, 0.2);
  p.set("segmentation.cylinders", "false");
  p.set("segmentation.cell_px", "12");
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_FALSE(sets[1].cylinders) << "an earlier change is kept in the later set";
  EXPECT_EQ(sets[1].cell_px, 12);
  EXPECT_DOUBLE_EQ(sets[1].max_radius_m, 0.2);
  expect_throw_with<afford::ParameterError>([&] { p.set("segmentation.min_radius_m", "0.3"); },
                                            {"max_radius_m must exceed min_radius_m"});
  EXPECT_EQ(sets.size(), 2u);
  p.set("segmentation.seed", "7");
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[2].seed, 7u);
  EXPECT_DOUBLE_EQ(sets[2].min_radius_m, start.min_radius_m) << "the refused value is not kept";
}

TEST(Simulator, RaysHitBoxesCylindersAndPlanesWhereGeometrySaysSo) {
  const auto scene = sim::Scene::parse(R"(
name: t
objects:
  - {name: box, shape: box, size: [1, 1, 1], position: [5, 0, 0]}
  - {name: can, shape: cylinder, radius: 0.5, length: 2, position: [0, 5, 0]}
  - {name: tilted, shape: plane, size: [2, 2], position: [0, 0, 5], rpy_deg: [0, 30, 0]}
)",
                                       "inline");
  const sim::RayCaster rc(scene);
  sim::Hit h;
  ASSERT_TRUE(rc.cast({0, 0, 0}, {1, 0, 0}, 100, &h));
  EXPECT_EQ(h.object, 0);
  EXPECT_EQ(h.face, 1);  // -x face
  EXPECT_NEAR(h.t, 4.5, 1e-9);
  EXPECT_TRUE(h.n_W.isApprox(Eigen::Vector3d(-1, 0, 0)));
  ASSERT_TRUE(rc.cast({0, 0, 0}, {0, 1, 0}, 100, &h));
  EXPECT_EQ(h.object, 1);
  EXPECT_EQ(h.face, 0);
  EXPECT_NEAR(h.t, 4.5, 1e-9);
  ASSERT_TRUE(rc.cast({0, 5, 3}, {0, 0, -1}, 100, &h));  // from above onto the cap
  EXPECT_EQ(h.face, 1);
  EXPECT_NEAR(h.t, 2.0, 1e-9);
  ASSERT_TRUE(rc.cast({0, 0, 0}, {0, 0, 1}, 100, &h));
  EXPECT_EQ(h.object, 2);
  EXPECT_NEAR(h.t, 5.0, 1e-9);
  EXPECT_NEAR(std::abs(h.n_W.dot(Eigen::Vector3d(std::sin(M_PI / 6), 0, std::cos(M_PI / 6)))), 1.0,
              1e-9);
  EXPECT_FALSE(rc.cast({0, 0, 0}, {-1, 0, 0}, 100, &h));
  EXPECT_FALSE(rc.cast({0, 0, 0}, {1, 0, 0}, 4.0, &h)) << "beyond t_max";
}

TEST(Simulator, DepthNoiseFollowsTheModel) {
  // A wall 2 m in front of the camera: the depth spread is sigma(2 m) = 1.425e-3 * 4 = 5.7 mm.
  const auto scene = sim::Scene::parse(
      "name: wall\nobjects:\n  - {name: wall, shape: box, size: [0.1, 10, 10], position: [2.05, 0, "
      "0]}\n",
      "inline");
  const sim::RayCaster rc(scene);
  const sim::Camera cam;
  const auto f = cam.render(rc, sim::look_at({0, 0, 0}, {1, 0, 0}), 11);
  double s = 0, s2 = 0;
  int n = 0;
  for (const auto& p : f.points_C) {
    if (!std::isfinite(p.z())) continue;
    s += p.z();
    s2 += p.z() * p.z();
    ++n;
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 2.0, 0.001);
  EXPECT_NEAR(sd, 1.425e-3 * 4, 0.0003);
  const double missing = 1.0 - static_cast<double>(n) / static_cast<double>(f.points_C.size());
  EXPECT_NEAR(missing, 0.005, 0.002) << "dropout";
  // Deterministic for a seed.
  const auto g = cam.render(rc, sim::look_at({0, 0, 0}, {1, 0, 0}), 11);
  EXPECT_EQ(0, std::memcmp(f.points_C.data(), g.points_C.data(),
                           f.points_C.size() * sizeof(Eigen::Vector3f)));
}

TEST(Simulator, MalformedScenesNameTheLine) {
  expect_throw_with<sim::SceneError>(
      [] {
        sim::Scene::parse("name: x\nobjects:\n  - {name: a, shape: sphere, position: [0, 0, 0]}\n",
                          "s.yaml");
      },
      {"s.yaml:3", "sphere"});
  expect_throw_with<sim::SceneError>(
      [] {
        sim::Scene::parse(
            "name: x\nobjects:\n  - {name: a, shape: box, size: [1, 1, -1], position: [0, 0, 0]}\n",
            "s.yaml");
      },
      {"s.yaml:3", "> 0"});
  expect_throw_with<sim::SceneError>(
      [] {
        sim::Scene::parse(
            "name: x\nobjects:\n  - {name: a, shape: box, size: [1, 1, 1], position: [0, 0, 0], "
            "colour: red}\n",
            "s.yaml");
      },
      {"unknown key 'colour'"});
  expect_throw_with<sim::SceneError>(
      [] {
        sim::Scene::parse(
            "name: x\nobjects:\n  - {name: a, shape: box, size: [1, 1, 1], position: [0, 0, 0]}\n  "
            "- {name: a, shape: box, size: [1, 1, 1], position: [0, 0, 0]}\n",
            "s.yaml");
      },
      {"s.yaml:4", "duplicate object name 'a'"});
  expect_throw_with<sim::SceneError>(
      [] {
        sim::Scene::parse(
            "name: x\nobjects:\n  - {name: d, shape: box, size: [1, 1, 1], position: [0, 0, 0], "
            "physics: {kind: hinge}}\n",
            "s.yaml");
      },
      {"hinge_point"});
  expect_throw_with<sim::SceneError>([] { sim::Scene::parse("name: x\nobjects: [\n", "s.yaml"); },
                                     {"malformed YAML"});
  expect_throw_with<sim::SceneError>([] { sim::Scene::load("/nonexistent.yaml"); },
                                     {"cannot read scene"});
}

TEST(Simulator, ShippedScenesLoadWithTheirPhysics) {
  const auto door = sim::Scene::load(kScenes + "/swing-door.yaml");
  EXPECT_EQ(door.object("door_left").physics.kind, sim::Physics::Kind::fixed);
  EXPECT_EQ(door.object("door_right").physics.kind, sim::Physics::Kind::hinge);
  EXPECT_GE(door.cameras.size(), 3u);
  const auto stairs = sim::Scene::load(kScenes + "/staircase.yaml");
  EXPECT_EQ(sim::cylinder_surfaces(stairs).size(), 4u);  // two handrails, two posts
  const auto table = sim::Scene::load(kScenes + "/table.yaml");
  EXPECT_EQ(table.object("chair_seat").physics.kind, sim::Physics::Kind::movable);
}

}  // namespace
