// The segmentation on real depth-sensor scans ($AFFORD_TEST_DATA/pointclouds, tests/data/README.md
// tells what each shows and which way is up): table tops, floors and walls are planes of sensible
// area and normal, stair treads horizontal planes at the right spacing, cans and mugs cylinders of
// plausible radius. Every file loads, whatever its PCD version, encoding or invalid-point marker.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <afford/perception/io.hpp>
#include <afford/perception/segmentation.hpp>

#include "test_support.hpp"

namespace {

namespace per = afford::perception;
using per::GravityRelation;
using per::Primitive;
using per::PrimitiveType;

constexpr double kDeg = std::numbers::pi / 180.0;

struct Scan {
  per::Cloud cloud;
  per::SegmentationResult result;
  Eigen::Vector3d up;
};

// The scan of `file` segmented with gravity opposite to `up`; nullopt without the test data.
std::optional<Scan> segment(const std::string& file, const Eigen::Vector3d& up) {
  const auto path = afford::testing::test_data("pointclouds/" + file);
  if (!path) return std::nullopt;
  Scan s;
  s.up = up.normalized();
  s.cloud = per::load_cloud(*path);
  per::Segmenter seg;
  s.result = seg.segment(s.cloud, s.up);
  return s;
}

// const Scan& VAR = the segmented scan, or the test skips (no test data).
#define SCAN_OR_SKIP(var, file, ...)                     \
  const auto var##_or_none = segment(file, __VA_ARGS__); \
  if (!var##_or_none) GTEST_SKIP() << "no test data";    \
  const Scan& var = *var##_or_none

std::vector<const Primitive*> planes(const Scan& s, GravityRelation g) {
  std::vector<const Primitive*> out;
  for (const auto& p : s.result.primitives) {
    if (p.type == PrimitiveType::plane && p.gravity == g) out.push_back(&p);
  }
  return out;
}

std::vector<const Primitive*> cylinders(const Scan& s, double r_min, double r_max,
                                        GravityRelation g) {
  std::vector<const Primitive*> out;
  for (const auto& p : s.result.primitives) {
    if (p.type == PrimitiveType::cylinder && p.gravity == g && p.radius_m >= r_min &&
        p.radius_m <= r_max) {
      out.push_back(&p);
    }
  }
  return out;
}

// Height of a horizontal plane's surface above the sensor's origin along up... as the plane offset:
// n . p + d = 0 with n = up gives the sensor's height above the plane: d.
double height_of_sensor(const Primitive& p) {
  return p.offset_m;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

TEST(RealScans, TableTopAndMugOfTheStereoScan) {
  SCAN_OR_SKIP(s, "table_scene_mug_stereo_textured.pcd", {0.016, -0.838, -0.546});
  ASSERT_FALSE(s.result.primitives.empty());
  const Primitive& table = s.result.primitives[0];  // largest first
  EXPECT_EQ(table.gravity, GravityRelation::horizontal_up);
  EXPECT_LT(table.angle_to_up_deg, 2.0);
  EXPECT_NEAR(height_of_sensor(table), 0.53, 0.03);  // SOURCES.md: camera 0.53 m above the table
  EXPECT_NEAR(table.area_m2, 0.193, 0.04);           // the tilted table top of pcl-1.13.md's trap
  EXPECT_FALSE(planes(s, GravityRelation::vertical).empty()) << "the wall behind";
  int mug = 0;  // a mug of r ~ 4 cm, with a handle; this stereo scan's noise is not Kinect-like
  for (const auto& p : s.result.primitives) {
    mug += p.type == PrimitiveType::cylinder && p.radius_m > 0.03 && p.radius_m < 0.06 &&
           p.centroid_S.norm() < 1.0;
  }
  EXPECT_GE(mug, 1) << "the mug, 0.8 m from the camera";
}

TEST(RealScans, FloorAndBottlesOfTheMilkCartonScan) {
  SCAN_OR_SKIP(s, "milk_cartoon_all_small_clorox.pcd", {0.006, -0.821, -0.570});
  const auto floors = planes(s, GravityRelation::horizontal_up);
  ASSERT_FALSE(floors.empty());
  EXPECT_NEAR(height_of_sensor(*floors[0]), 0.46, 0.03);
  EXPECT_GT(floors[0]->area_m2, 1.5);
  EXPECT_FALSE(cylinders(s, 0.02, 0.08, GravityRelation::vertical).empty()) << "bottles";
  EXPECT_GE(planes(s, GravityRelation::vertical).size(), 1u) << "the milk carton's sides";
}

TEST(RealScans, FloorAndWallsOfTheOffice) {
  SCAN_OR_SKIP(s, "office1.pcd", {-0.078, -0.997, 0.008});
  bool floor = false, back_wall = false, side_wall = false;
  for (const auto* p : planes(s, GravityRelation::horizontal_up)) {
    floor |= std::abs(height_of_sensor(*p) - 1.35) < 0.06 && p->area_m2 > 1.0;
  }
  for (const auto* p : planes(s, GravityRelation::vertical)) {
    back_wall |= angle_deg(p->normal_S, {0, 0, -1}) < 5 && p->offset_m > 4.8 && p->offset_m < 5.2 &&
                 p->area_m2 > 1;
    side_wall |= angle_deg(p->normal_S, {-0.98, -0.02, -0.19}) < 5 && p->area_m2 > 1;
  }
  EXPECT_TRUE(floor) << "floor 1.35 m below the camera";
  EXPECT_TRUE(back_wall) << "back wall at z = 5.05";
  EXPECT_TRUE(side_wall) << "side wall / cabinets";
}

TEST(RealScans, FloorAndCabinetOfTheRegionGrowingTutorial) {
  SCAN_OR_SKIP(s, "region_growing_rgb_tutorial.pcd", {0.068, -0.845, -0.530});
  const auto floors = planes(s, GravityRelation::horizontal_up);
  ASSERT_FALSE(floors.empty());
  EXPECT_NEAR(height_of_sensor(*floors[0]), 0.80, 0.03);
  EXPECT_GT(floors[0]->area_m2, 2.0);
  bool cabinet = false;
  for (const auto* p : planes(s, GravityRelation::vertical))
    cabinet |= angle_deg(p->normal_S, {0.98, 0.13, -0.11}) < 6;
  EXPECT_TRUE(cabinet);
}

TEST(RealScans, TableAndCylindricalObjectsOfOsd) {
  SCAN_OR_SKIP(s, "mOSD_test33.pcd", {0.004, -0.829, -0.560});
  const auto tables = planes(s, GravityRelation::horizontal_up);
  ASSERT_FALSE(tables.empty());
  EXPECT_NEAR(height_of_sensor(*tables[0]), 0.59, 0.03);
  // A Pringles can (r 37.5 mm) and a mug standing on the table.
  EXPECT_GE(cylinders(s, 0.025, 0.06, GravityRelation::vertical).size(), 2u);

  SCAN_OR_SKIP(s50, "mOSD_test50.pcd", {-0.001, -0.803, -0.597});
  ASSERT_FALSE(planes(s50, GravityRelation::horizontal_up).empty());
  EXPECT_NEAR(height_of_sensor(*planes(s50, GravityRelation::horizontal_up)[0]), 0.59, 0.03);
  int plausible = 0;
  for (const auto& p : s50.result.primitives) {
    plausible +=
        p.type == PrimitiveType::cylinder && p.radius_m > 0.02 && p.radius_m < 0.06 ? 1 : 0;
  }
  EXPECT_GE(plausible, 1) << "the pill tube or the can lying on its side";
}

TEST(RealScans, FloorAndTableOfTheUnorganizedLaserScan) {
  SCAN_OR_SKIP(s, "table_scene_lms400_downsampled.pcd", {0.007, 0.875, 0.483});
  EXPECT_EQ(s.cloud.height, 1u) << "unorganized ascii PCD";
  const auto h = planes(s, GravityRelation::horizontal_up);
  ASSERT_GE(h.size(), 2u);
  EXPECT_NEAR(height_of_sensor(*h[0]), 1.18, 0.03) << "floor 1.18 m below the sensor";
  EXPECT_NEAR(height_of_sensor(*h[0]) - height_of_sensor(*h[1]), 0.70, 0.04)
      << "table top 0.70 m above the floor";
}

TEST(RealScans, TreadsOfTheKinect2Staircase) {
  // Frame x down, y forward, z lateral: up = -x. 109 invalid points are (0, 0, 0).
  SCAN_OR_SKIP(s0, "stairs_kinect2_0000_cloud.pcd", {-1, 0, 0});
  EXPECT_EQ(s0.cloud.width, 512u);
  std::vector<double> levels;
  for (const auto* p : planes(s0, GravityRelation::horizontal_up)) {
    if (p->area_m2 > 0.1) levels.push_back(height_of_sensor(*p));
  }
  for (const double expected : {0.97, 0.89, 0.78}) {
    EXPECT_TRUE(std::any_of(levels.begin(), levels.end(),
                            [&](double l) { return std::abs(l - expected) < 0.02; }))
        << "a horizontal level at x = " << expected;
  }
  // The frontal view: the floor and at least three treads, 7-13 cm apart, and risers.
  SCAN_OR_SKIP(s1, "stairs_kinect2_0001_cloud.pcd", {-1, 0, 0});
  std::vector<double> treads;
  for (const auto* p : planes(s1, GravityRelation::horizontal_up)) {
    if (p->area_m2 > 0.15) treads.push_back(height_of_sensor(*p));
  }
  std::sort(treads.begin(), treads.end());
  treads.erase(std::unique(treads.begin(), treads.end(),
                           [](double a, double b) { return std::abs(a - b) < 0.04; }),
               treads.end());
  ASSERT_GE(treads.size(), 4u);
  for (size_t i = 1; i < treads.size(); ++i) {
    EXPECT_GT(treads[i] - treads[i - 1], 0.04);
    EXPECT_LT(treads[i] - treads[i - 1], 0.14);
  }
  EXPECT_GE(planes(s1, GravityRelation::vertical).size(), 3u) << "risers";
}

TEST(RealScans, StepsOfTheOldAsciiPcd) {
  // Header "VERSION .7", ascii, QVGA, NaN for invalid points.
  SCAN_OR_SKIP(s, "stairs_kinect_1347691665.301914845.pcd", {0.053, -0.621, -0.782});
  EXPECT_EQ(s.cloud.width, 320u);
  const auto treads = planes(s, GravityRelation::horizontal_up);
  const auto risers = planes(s, GravityRelation::vertical);
  ASSERT_GE(treads.size(), 2u);
  ASSERT_GE(risers.size(), 2u);
  EXPECT_NEAR(std::abs(height_of_sensor(*treads[0]) - height_of_sensor(*treads[1])), 0.16, 0.02)
      << "the rise";
  EXPECT_NEAR(std::abs(risers[0]->offset_m - risers[1]->offset_m), 0.31, 0.03) << "the going";
}

}  // namespace
