#include <afford/perception/io.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <afford/core/files.hpp>
#include <afford/perception/cloud_headers.hpp>

namespace afford::perception {

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return e;
}

// Point cloud files above this are refused (a 640x480 cloud is ~5 MB, a dense scan ~1 GB).
constexpr uintmax_t kMaxCloudFileBytes = 4ull << 30;

}  // namespace

Cloud load_cloud(const std::string& path) {
  uintmax_t size = 0;
  try {  // a regular file: a device (/dev/zero) would be read without end
    size = files::check_input(path, kMaxCloudFileBytes, "point cloud");
  } catch (const files::FileError& e) {
    throw InputError(e.what());
  }
  if (size == 0) throw InputError(fmt::format("{}: empty file", path));
  const std::string ext = lower_ext(path);
  pcl::PointCloud<pcl::PointXYZ> pc;
  int rc = -1;
  if (ext == ".pcd") {
    std::ifstream in(path, std::ios::binary);
    check_pcd_header(in, path, size);
    pcl::PCDReader reader;
    rc = reader.read(path, pc);
  } else if (ext == ".ply") {
    std::ifstream in(path, std::ios::binary);
    std::string magic;
    std::getline(in, magic);
    if (magic.rfind("ply", 0) != 0)
      throw InputError(fmt::format("{}: not a PLY file (no 'ply' magic)", path));
    in.clear();
    in.seekg(0);
    check_ply_header(in, path, size);
    pcl::PLYReader reader;
    rc = reader.read(path, pc);
  } else {
    throw InputError(
        fmt::format("{}: unknown point cloud format '{}' (give .pcd or .ply)", path, ext));
  }
  if (rc < 0) throw InputError(fmt::format("{}: PCL could not read the file (code {})", path, rc));
  if (pc.empty()) throw InputError(fmt::format("{}: the file holds no points", path));
  Cloud c;
  c.width = pc.width;
  c.height = pc.height;
  c.frame_id = "sensor";
  c.viewpoint_S = pc.sensor_origin_.head<3>();
  c.points_S.resize(pc.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < pc.size(); ++i) {
    const auto& p = pc[i];
    c.points_S[i] = Eigen::Vector3f(p.x, p.y, p.z);
    if (!valid(c.points_S[i])) c.points_S[i] = Eigen::Vector3f(nan, nan, nan);
  }
  return c;
}

void save_pcd(const Cloud& cloud, const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> pc;
  pc.width = cloud.width;
  pc.height = std::max<uint32_t>(cloud.height, 1);
  pc.is_dense = false;
  pc.resize(cloud.points_S.size());
  pc.width = cloud.width;
  pc.height = std::max<uint32_t>(cloud.height, 1);
  for (size_t i = 0; i < cloud.points_S.size(); ++i) {
    pc[i].x = cloud.points_S[i].x();
    pc[i].y = cloud.points_S[i].y();
    pc[i].z = cloud.points_S[i].z();
  }
  pc.sensor_origin_.head<3>() = cloud.viewpoint_S;
  // Never over a device, FIFO or link; no half file.
  files::write_atomically(path, [&](const std::string& tmp) {
    if (pcl::io::savePCDFileBinaryCompressed(tmp, pc) < 0)
      throw files::FileError(fmt::format("cannot write '{}'", path));
  });
}

}  // namespace afford::perception
