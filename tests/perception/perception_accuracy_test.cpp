// Accuracy of the segmentation on the shipped scenes, against the scenes' ground truth (issue 5):
// every visible planar face above the set size and every visible cylinder is found, normal error
// <= 3 deg, plane offset <= 2 cm, cylinder radius error <= 1 cm, axis error <= 5 deg, at 1-3 m with
// the Kinect-like noise on.
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "scene_accuracy.hpp"

namespace {

using afford::test::check_view;

struct View {
  const char* scene;
  const char* camera;
};

class SceneAccuracy : public ::testing::TestWithParam<View> {};

TEST_P(SceneAccuracy, EveryVisibleSurfaceIsFoundWithinTolerance) {
  const View v = GetParam();
  const auto scene =
      afford::sim::Scene::load(std::string(AFFORD_SCENES_DIR) + "/" + v.scene + ".yaml");
  const auto rep = check_view(scene, v.camera, {}, {}, /*seed=*/7);
  ASSERT_GE(rep.checks.size(), 2u) << "the view should show several surfaces";
  for (const auto& c : rep.checks) {
    const std::string what =
        c.cylinder ? fmt::format(
                         "{} (cylinder, {:.2f} m, {} px): axis {:.2f} deg, radius error {:.1f} mm, "
                         "primitive {}",
                         c.name, c.range_m, c.pixels, c.normal_error_deg, c.radius_signed_m * 1e3,
                         c.primitive)
                   : fmt::format(
                         "{} (plane, {:.2f} m, {} px around ({:.0f}, {:.0f})): normal {:.2f} deg, "
                         "offset {:.1f} mm, "
                         "primitive {}",
                         c.name, c.range_m, c.pixels, c.image_centre.x(), c.image_centre.y(),
                         c.normal_error_deg, c.offset_error_m * 1e3, c.primitive);
    EXPECT_TRUE(c.found) << what << ": " << c.why;
    if (std::getenv("AFFORD_TEST_VERBOSE")) {
      std::printf("  %s %s %s\n", c.found ? "ok  " : "FAIL", what.c_str(), c.why.c_str());
    }
    RecordProperty(c.name, what);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SceneAccuracy,
    ::testing::Values(View{"staircase", "front_1m"}, View{"staircase", "front_2m"},
                      View{"staircase", "oblique_3m"}, View{"table", "front_1m"},
                      View{"table", "front_2m"}, View{"table", "oblique_3m"},
                      View{"swing-door", "front_1m"}, View{"swing-door", "front_2m"},
                      View{"swing-door", "oblique_3m"}),
    [](const auto& info) {
      std::string n = std::string(info.param.scene) + "_" + info.param.camera;
      for (auto& ch : n) {
        if (!isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return n;
    });

}  // namespace
