// Unorganized clouds -> range images (pcl::RangeImage) so that the organized segmentation applies.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/range_image/range_image.h>

#include <afford/perception/segmentation.hpp>

namespace afford::perception {

namespace {
constexpr int kOutlierNeighbours =
    8;  // statistical outlier removal: mean distance to 8 neighbours...
constexpr double kOutlierStddevs =
    2.0;  // ... more than 2 standard deviations above the mean: outlier
}  // namespace

Cloud organize(const Cloud& in, double voxel_m) {
  auto pc = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : in.points_S) {
    if (valid(p)) pc->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  if (pc->empty()) throw InputError(fmt::format("no valid point among {}", in.points_S.size()));
  auto filtered = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (voxel_m > 0) {
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setInputCloud(pc);
    vg.setLeafSize(voxel_m, voxel_m, voxel_m);
    vg.filter(*filtered);
  } else {
    *filtered = *pc;
  }
  auto clean = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (filtered->size() > kOutlierNeighbours + 1) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(filtered);
    sor.setMeanK(kOutlierNeighbours);
    sor.setStddevMulThresh(kOutlierStddevs);
    sor.filter(*clean);
  } else {
    clean = filtered;
  }
  if (clean->size() < 3) throw InputError("fewer than 3 points remain after filtering");
  // Look along the mean direction of the points from the viewpoint, at the angular resolution of
  // one voxel at the 90th percentile of range (fewer holes than at the median).
  const Eigen::Vector3f vp = in.viewpoint_S;
  Eigen::Vector3f mean_dir = Eigen::Vector3f::Zero();
  std::vector<float> ranges;
  ranges.reserve(clean->size());
  for (const auto& p : *clean) {
    const Eigen::Vector3f d = p.getVector3fMap() - vp;
    ranges.push_back(d.norm());
    if (ranges.back() > 0) mean_dir += d / ranges.back();
  }
  if (mean_dir.norm() < 1e-6)
    throw InputError("the points surround the viewpoint: no single view direction");
  mean_dir.normalize();
  std::nth_element(ranges.begin(), ranges.begin() + ranges.size() * 9 / 10, ranges.end());
  const float r90 = std::max(ranges[ranges.size() * 9 / 10], 1e-3f);
  const float resolution = static_cast<float>(std::max(voxel_m, 1e-3)) / r90;
  Eigen::Affine3f X_SV = Eigen::Affine3f::Identity();  // virtual camera: z along mean_dir
  const Eigen::Vector3f z = mean_dir;
  const Eigen::Vector3f x = z.unitOrthogonal();
  X_SV.linear() << x, z.cross(x), z;
  X_SV.translation() = vp;
  pcl::RangeImage ri;
  ri.createFromPointCloud(*clean, resolution, pcl::deg2rad(360.0f), pcl::deg2rad(180.0f), X_SV,
                          pcl::RangeImage::CAMERA_FRAME, 0.0f, 0.0f, 0);
  Cloud out;
  out.width = ri.width;
  out.height = ri.height;
  out.frame_id = in.frame_id;
  out.viewpoint_S = vp;
  out.points_S.resize(ri.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < ri.size(); ++i) {
    const auto& p = ri[i];
    out.points_S[i] =
        std::isfinite(p.range) ? Eigen::Vector3f(p.x, p.y, p.z) : Eigen::Vector3f(nan, nan, nan);
  }
  if (out.height < 2) throw InputError("the range image of the cloud has a single row");
  return out;
}

}  // namespace afford::perception
