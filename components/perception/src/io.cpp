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

#include <afford/core/files.hpp>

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

// Header counts are bounded so that their products cannot overflow (2^31 points).
constexpr uint64_t kMaxHeaderCount = 1ull << 31;
// A field's COUNT (PCL's feature histograms have a few hundred).
constexpr uint64_t kMaxFieldCount = 1u << 16;
// Point cloud files above this are refused (a 640x480 cloud is ~5 MB, a dense scan ~1 GB).
constexpr uintmax_t kMaxCloudFileBytes = 4ull << 30;

uint64_t header_number(const std::string& path, const std::string& key, const std::string& text) {
  // Digits only: std::stoull took "-1" for 2^64 - 1, and the header check passed.
  const auto x = files::parse_count(text);
  if (!x) throw InputError(fmt::format("{}: PCD header {} '{}' is not a count", path, key, text));
  if (*x > kMaxHeaderCount)
    throw InputError(
        fmt::format("{}: PCD header {} {} is more than {}", path, key, *x, kMaxHeaderCount));
  return *x;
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
  for (size_t i = 0; i < sizes.size(); ++i) {
    const uint64_t size = header_number(path, "SIZE", sizes[i]);
    const uint64_t count = header_number(path, "COUNT", counts[i]);
    if (size != 1 && size != 2 && size != 4 && size != 8)
      throw InputError(fmt::format("{}: PCD field '{}' has SIZE {} (1, 2, 4 or 8 bytes)", path,
                                   fields[i], size));
    if (count == 0 || count > kMaxFieldCount)
      throw InputError(fmt::format("{}: PCD field '{}' has COUNT {} (1 to {})", path, fields[i],
                                   count, kMaxFieldCount));
    point_bytes += size * count;
  }
  const uintmax_t payload = file_size - std::min<uintmax_t>(file_size, header_bytes);
  check_pcd_payload(in, path, data_kind[0], points, point_bytes, payload);
}

// The bytes of a PLY scalar type (0: unknown).
int ply_type_bytes(const std::string& t) {
  static const std::map<std::string, int> kBytes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kBytes.find(t);
  return it == kBytes.end() ? 0 : it->second;
}

/// Checks a PLY header before PCL sees the file (its reader asserts on an element count past
/// 2^32): the format, known property types, and element counts the payload can hold (binary: the
/// rows' bytes, lists counted at their length byte; ascii: a line of at least 2 bytes per row).
void check_ply(const std::string& path, uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::string line, format;
  size_t header_bytes = 0;
  uint64_t rows = 0, bytes = 0, row_bytes = 0, count = 0;
  const auto close_element = [&] { bytes += count * row_bytes; };
  bool end = false;
  for (int n = 0; n < 1000 && !end && std::getline(in, line); ++n) {
    header_bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key, a, b, c;
    ls >> key >> a >> b >> c;
    if (key == "format") {
      format = a;
    } else if (key == "element") {
      close_element();
      const auto k = files::parse_count(b);
      if (!k || *k > kMaxHeaderCount)
        throw InputError(fmt::format("{}: PLY element '{}' has count '{}' (0 to {})", path, a, b,
                                     kMaxHeaderCount));
      count = *k;
      rows += count;
      row_bytes = 0;
    } else if (key == "property") {
      const bool list = a == "list";
      const int size = ply_type_bytes(a == "list" ? b : a);
      if (size == 0 || (list && ply_type_bytes(c) == 0))
        throw InputError(fmt::format("{}: PLY property '{}': unknown type", path, line));
      row_bytes += static_cast<uint64_t>(size);  // a list: its length field at least
    } else if (key == "end_header") {
      end = true;
    }
  }
  close_element();
  if (!end) throw InputError(fmt::format("{}: PLY header has no end_header", path));
  const uintmax_t payload = file_size - std::min<uintmax_t>(file_size, header_bytes);
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    throw InputError(fmt::format("{}: PLY format '{}' (ascii or binary)", path, format));
  if (ascii ? 2 * rows > payload : bytes > payload)
    throw InputError(
        fmt::format("{}: truncated: the PLY header's elements need {} bytes, the "
                    "file has {}",
                    path, ascii ? 2 * rows : bytes, payload));
}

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
    check_pcd(path, size);
    pcl::PCDReader reader;
    rc = reader.read(path, pc);
  } else if (ext == ".ply") {
    std::ifstream in(path, std::ios::binary);
    std::string magic;
    std::getline(in, magic);
    if (magic.rfind("ply", 0) != 0)
      throw InputError(fmt::format("{}: not a PLY file (no 'ply' magic)", path));
    check_ply(path, size);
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
