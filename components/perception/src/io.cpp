#include <afford/perception/io.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace afford::perception {

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return e;
}

using PcdHeader = std::map<std::string, std::vector<std::string>>;

// The header's lines up to DATA (at most 64), and how many bytes they take.
PcdHeader read_pcd_header(std::ifstream& in, const std::string& path, size_t* header_bytes) {
  PcdHeader h;
  std::string line;
  bool data = false;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    *header_bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    std::vector<std::string> vals;
    for (std::string v; ls >> v;) vals.push_back(v);
    h[key] = vals;
    if (key == "DATA") {
      data = true;
      break;
    }
  }
  if (!data || !h.count("FIELDS"))
    throw InputError(fmt::format("{}: not a PCD file (no FIELDS ... DATA header)", path));
  return h;
}

uint64_t header_number(const std::string& path, const std::string& key, const std::string& text) {
  try {
    size_t used = 0;
    const uint64_t x = std::stoull(text, &used);
    if (used == text.size()) return x;
  } catch (const std::exception&) {
  }
  throw InputError(fmt::format("{}: PCD header {} '{}' is not a number", path, key, text));
}

// The payload's size against what the header says: binary, binary_compressed or ascii.
void check_pcd_payload(std::ifstream& in, const std::string& path, const std::string& kind,
                       uint64_t points, uint64_t point_bytes, uintmax_t payload) {
  if (kind == "binary") {
    if (payload < points * point_bytes)
      throw InputError(
          fmt::format("{}: truncated: binary PCD of {} points needs {} data bytes, file has {}",
                      path, points, points * point_bytes, payload));
  } else if (kind == "binary_compressed") {
    uint32_t sizes_hdr[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes_hdr), sizeof(sizes_hdr));
    if (!in || payload < 8 + static_cast<uintmax_t>(sizes_hdr[0]))
      throw InputError(fmt::format("{}: truncated: compressed PCD data of {} bytes, file has {}",
                                   path, in ? sizes_hdr[0] : 0, payload > 8 ? payload - 8 : 0));
    if (sizes_hdr[1] != points * point_bytes)
      throw InputError(
          fmt::format("{}: corrupt: compressed PCD unpacks to {} bytes, {} points need {}", path,
                      sizes_hdr[1], points, points * point_bytes));
  } else if (kind == "ascii") {
    uint64_t lines = 0;
    for (std::string l; std::getline(in, l);) {
      if (!l.empty() && l != "\r") ++lines;
    }
    if (lines < points)
      throw InputError(fmt::format("{}: truncated: ascii PCD of {} points has {} data lines", path,
                                   points, lines));
  } else {
    throw InputError(fmt::format("{}: unknown PCD DATA '{}'", path, kind));
  }
}

/// Checks a PCD header before PCL sees the file: PCL's reader crashes on some malformed headers
/// and reads past the end of truncated binary data.
void check_pcd(const std::string& path, uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  size_t header_bytes = 0;
  PcdHeader h = read_pcd_header(in, path, &header_bytes);
  const auto& fields = h["FIELDS"];
  for (const char* f : {"x", "y", "z"}) {
    if (std::find(fields.begin(), fields.end(), f) == fields.end())
      throw InputError(
          fmt::format("{}: PCD has no field '{}' (fields: {})", path, f, fmt::join(fields, " ")));
  }
  const auto num = [&](const char* key) -> uint64_t {
    if (!h.count(key) || h[key].empty())
      throw InputError(fmt::format("{}: PCD header has no {}", path, key));
    return header_number(path, key, h[key][0]);
  };
  const uint64_t width = num("WIDTH"), height = num("HEIGHT");
  const uint64_t points = h.count("POINTS") ? num("POINTS") : width * height;
  if (points == 0 || width * height != points)
    throw InputError(
        fmt::format("{}: PCD header says {} x {} but {} points", path, width, height, points));
  const auto& data_kind = h["DATA"];
  if (data_kind.empty())
    throw InputError(fmt::format("{}: PCD header has an empty DATA line", path));
  const auto& sizes = h["SIZE"];
  std::vector<std::string> counts =
      h.count("COUNT") ? h["COUNT"] : std::vector<std::string>(fields.size(), "1");
  if (sizes.size() != fields.size() || counts.size() != fields.size())
    throw InputError(fmt::format("{}: PCD header: FIELDS, SIZE and COUNT differ in length", path));
  uint64_t point_bytes = 0;
  for (size_t i = 0; i < sizes.size(); ++i)
    point_bytes += header_number(path, "SIZE", sizes[i]) * header_number(path, "COUNT", counts[i]);
  const uintmax_t payload = file_size - std::min<uintmax_t>(file_size, header_bytes);
  check_pcd_payload(in, path, data_kind[0], points, point_bytes, payload);
}

}  // namespace

Cloud load_cloud(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: no such file", path));
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) throw InputError(fmt::format("{}: empty file", path));
  const std::string ext = lower_ext(path);
  pcl::PointCloud<pcl::PointXYZ> pc;
  int rc = -1;
  if (ext == ".pcd") {
    check_pcd(path, size);
    pcl::PCDReader reader;
    rc = reader.read(path, pc);
  } else if (ext == ".ply") {
    std::ifstream in(path, std::ios::binary);
    std::string magic;
    std::getline(in, magic);
    if (magic.rfind("ply", 0) != 0)
      throw InputError(fmt::format("{}: not a PLY file (no 'ply' magic)", path));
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
  if (pcl::io::savePCDFileBinaryCompressed(path, pc) < 0)
    throw InputError(fmt::format("{}: cannot write", path));
}

}  // namespace afford::perception
