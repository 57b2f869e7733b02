// Issue 22: `--gravity auto`, gravity from the scene's support surfaces (perception/gravity.hpp).
// On the rendered scenes against the scene's own gravity; on the real scans against the "up" of
// tests/data/README.md (estimated from plane fits by a person when the files were collected); and
// the cases it must refuse rather than guess: a scan whose frame is not an upright camera's.
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <afford/perception/gravity.hpp>
#include <afford/perception/io.hpp>

#include "real_scans.hpp"
#include "scene_accuracy.hpp"
#include "test_support.hpp"

namespace {

namespace per = afford::perception;

constexpr double kDeg = std::numbers::pi / 180.0;
// The estimate may differ from the reference by this much: the scene accuracy test's normal limit.
constexpr double kMaxErrorDeg = 3.0;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

// The share of a rendered view's valid pixels on faces that face up (a floor, a table top, a
// tread): from the renderer's face labels, each face's normal fitted to its own pixels.
double support_share(const afford::sim::DepthFrame& f, const Eigen::Vector3d& up_C) {
  std::map<int32_t, std::vector<Eigen::Vector3d>> faces;
  int valid = 0;
  for (size_t i = 0; i < f.points_C.size(); ++i) {
    if (f.label[i] < 0 || !f.points_C[i].allFinite()) continue;
    ++valid;
    faces[f.label[i]].push_back(f.points_C[i].cast<double>());
  }
  int support = 0;
  for (const auto& [label, pts] : faces) {
    if (pts.size() < 10) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) C += (p - mean) * (p - mean).transpose();
    const Eigen::Vector3d n =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(0);
    if (std::abs(n.dot(up_C)) > std::cos(5.0 * kDeg)) support += static_cast<int>(pts.size());
  }
  return valid ? static_cast<double>(support) / valid : 0.0;
}

// Where a view shows a support surface, the estimate is the scene's gravity; where it shows none
// (the door and the wall seen from close up), it says so and keeps the prior.
TEST(GravityEstimate, TheScenesGiveTheirOwnGravity) {
  for (const char* scene_name : {"staircase", "table", "swing-door"}) {
    const auto scene =
        afford::sim::Scene::load(std::string(AFFORD_SCENES_DIR) + "/" + scene_name + ".yaml");
    for (const auto& cam : scene.cameras) {
      afford::sim::DepthFrame frame;
      const per::Cloud cloud = afford::test::render_cloud(scene, cam.name, /*seed=*/3, &frame);
      const Eigen::Vector3d truth = afford::test::up_in_camera(scene, cam.name);
      const double share = support_share(frame, truth);
      const per::UpEstimate e = per::estimate_up(cloud);
      const double err = angle_deg(e.up_S, truth);
      std::printf("%s %s: support %.0f %% of the view; %s, %.2f deg off, %d planes, %.2f m2\n",
                  scene_name, cam.name.c_str(), 100 * share,
                  e.from_scene ? "estimated" : "no estimate", err, e.planes, e.area_m2);
      const std::string what = fmt::format("{} {}: support {:.3f}", scene_name, cam.name, share);
      // Between 2 and 8 % of the view either answer is right (the 5 % rule on noisy pixels).
      if (share >= 0.08) {
        EXPECT_TRUE(e.from_scene) << what;
        EXPECT_LE(err, kMaxErrorDeg) << what;
      } else if (share < 0.02) {
        EXPECT_FALSE(e.from_scene) << what;
      } else if (e.from_scene) {
        EXPECT_LE(err, kMaxErrorDeg) << what;
      }
    }
  }
}

TEST(GravityEstimate, TheRealScansGiveTheUpAPersonTook) {
  for (const auto& s : afford::testing::real_scans_up()) {
    if (!s.upright_camera) continue;  // the Kinect v2 frame (x down): --gravity auto does not apply
    const auto path = afford::testing::test_data("pointclouds/" + std::string(s.file));
    if (!path) GTEST_SKIP() << "no test data";
    const per::UpEstimate e = per::estimate_up(per::load_cloud(*path));
    const double err = angle_deg(e.up_S, s.up);
    std::printf("%s: %.2f deg off, %d planes, %.2f m2\n", std::string(s.file).c_str(), err,
                e.planes, e.area_m2);
    EXPECT_TRUE(e.from_scene) << s.file;
    EXPECT_LE(err, kMaxErrorDeg) << s.file;
  }
}

// A laser scan whose frame has y up: no surface faces an upright camera from below, so the
// estimate says it found none instead of taking a patch of clutter for the floor.
TEST(GravityEstimate, AFrameThatIsNoUprightCameraGivesNoEstimate) {
  const auto path = afford::testing::test_data("pointclouds/table_scene_lms400_downsampled.pcd");
  if (!path) GTEST_SKIP() << "no test data";
  const per::UpEstimate e = per::estimate_up(per::load_cloud(*path));
  EXPECT_FALSE(e.from_scene) << fmt::format("took ({:.3f}, {:.3f}, {:.3f}) from {} planes",
                                            e.up_S.x(), e.up_S.y(), e.up_S.z(), e.planes);
  EXPECT_EQ(e.up_S, Eigen::Vector3d(0, -1, 0));
}

}  // namespace
