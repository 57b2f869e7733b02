#pragma once
// The real scans' "up" (against gravity, in each file's own frame), as tests/data/README.md states
// it: the one list the tests and perception_bench read.
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace afford::testing {

struct RealScanUp {
  std::string_view file;  ///< under $AFFORD_TEST_DATA/pointclouds/
  Eigen::Vector3d up;
  bool upright_camera;  ///< an optical frame with y roughly down (what `--gravity auto` assumes)
};

/// The organized real scans with their up, in the README's order.
inline const std::vector<RealScanUp>& real_scans_up() {
  static const std::vector<RealScanUp> scans = {
      {"table_scene_mug_stereo_textured.pcd", {0.016, -0.838, -0.546}, true},
      {"milk_cartoon_all_small_clorox.pcd", {0.006, -0.821, -0.570}, true},
      {"office1.pcd", {-0.078, -0.997, 0.008}, true},
      {"region_growing_rgb_tutorial.pcd", {0.068, -0.845, -0.530}, true},
      {"mOSD_test33.pcd", {0.004, -0.829, -0.560}, true},
      {"mOSD_test50.pcd", {-0.001, -0.803, -0.597}, true},
      {"stairs_kinect2_0000_cloud.pcd", {-1, 0, 0}, false},  // Kinect v2 frame: x down
      {"stairs_kinect2_0001_cloud.pcd", {-1, 0, 0}, false},
      {"stairs_kinect_1347691665.301914845.pcd", {0.053, -0.621, -0.782}, true}};
  return scans;
}

/// The up of one of them (the file name as in the list); zero when it is not listed.
inline Eigen::Vector3d real_scan_up(std::string_view file) {
  for (const auto& s : real_scans_up()) {
    if (s.file == file) return s.up;
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace afford::testing
