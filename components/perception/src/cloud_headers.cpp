#include <afford/perception/cloud_headers.hpp>

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <pcl/io/lzf.h>

#include <afford/core/files.hpp>
#include <afford/perception/cloud.hpp>

namespace afford::perception {

namespace {

// Header counts are bounded so that their products cannot overflow (2^31 points).
constexpr uint64_t kMaxHeaderCount = 1ull << 31;
// A field's COUNT (PCL's feature histograms have a few hundred).
constexpr uint64_t kMaxFieldCount = 1u << 16;
// A header line (PCL's are short: the longest is FIELDS, a few hundred bytes).
constexpr size_t kMaxHeaderLineBytes = 1u << 16;
// PCL's binary writers pad the file up to the page they map (4 KiB): real PCDs end 3.9 KB after
// their last point. More than a page after it is not PCL's padding.
constexpr uintmax_t kMaxPaddingBytes = 4096;
// LZF's best case: a back reference of up to 264 bytes in 3 (liblzf's format), so a block never
// decodes to more than ~88 times its size; more is a corrupt size field, not a cloud.
constexpr uint64_t kMaxLzfRatio = 90;

// One line, refused when longer than the bound (a binary blob read as a header line).
bool header_line(std::istream& in, std::string& line, const std::string& name) {
  line.clear();
  for (int ch; (ch = in.get()) != std::char_traits<char>::eof();) {
    if (ch == '\n') return true;
    if (line.size() >= kMaxHeaderLineBytes)
      throw InputError(fmt::format("{}: a header line is longer than {} bytes (not a header)", name,
                                   kMaxHeaderLineBytes));
    line.push_back(static_cast<char>(ch));
  }
  return !line.empty();
}

using PcdHeader = std::map<std::string, std::vector<std::string>>;

// The header's lines up to DATA (at most 64), and how many bytes they take.
PcdHeader read_pcd_header(std::istream& in, const std::string& name, size_t* header_bytes) {
  PcdHeader h;
  std::string line;
  bool data = false;
  for (int n = 0; n < 64 && header_line(in, line, name); ++n) {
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
    throw InputError(fmt::format("{}: not a PCD file (no FIELDS ... DATA header)", name));
  return h;
}

uint64_t header_number(const std::string& name, const std::string& key, const std::string& text) {
  // Digits only: std::stoull took "-1" for 2^64 - 1, and the header check passed.
  const auto x = files::parse_count(text);
  if (!x) throw InputError(fmt::format("{}: PCD header {} '{}' is not a count", name, key, text));
  if (*x > kMaxHeaderCount)
    throw InputError(
        fmt::format("{}: PCD header {} {} is more than {}", name, key, *x, kMaxHeaderCount));
  return *x;
}

void check_padding(const std::string& name, uintmax_t after_bytes) {
  if (after_bytes > kMaxPaddingBytes)
    throw InputError(
        fmt::format("{}: {} bytes of trailing data after the last point (PCL pads at most {})",
                    name, after_bytes, kMaxPaddingBytes));
}

// binary_compressed: the sizes, the block within the file, and an LZF stream that decodes to
// exactly the points' bytes (a corrupt block decodes short, or not at all).
void check_compressed(std::istream& in, const std::string& name, uint64_t needed,
                      uintmax_t payload) {
  uint32_t sizes[2] = {0, 0};  // compressed, uncompressed (PCL's layout, little endian)
  in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
  if (!in || payload < 8 + static_cast<uintmax_t>(sizes[0]))
    throw InputError(fmt::format("{}: truncated: compressed PCD data of {} bytes, file has {}",
                                 name, in ? sizes[0] : 0, payload > 8 ? payload - 8 : 0));
  if (sizes[1] != needed)
    throw InputError(
        fmt::format("{}: corrupt: compressed PCD unpacks to {} bytes, the points need {}", name,
                    sizes[1], needed));
  if (sizes[0] == 0 || needed > kMaxLzfRatio * sizes[0])
    throw InputError(fmt::format("{}: corrupt: {} compressed bytes cannot hold {} (LZF)", name,
                                 sizes[0], needed));
  check_padding(name, payload - 8 - sizes[0]);
  std::vector<char> block(sizes[0]), points(needed);
  in.read(block.data(), static_cast<std::streamsize>(block.size()));
  const unsigned got = pcl::lzfDecompress(block.data(), sizes[0], points.data(), sizes[1]);
  if (got != sizes[1])
    throw InputError(fmt::format("{}: corrupt: the compressed PCD data does not decode to {} bytes",
                                 name, sizes[1]));
}

// The payload's size against what the header says: binary, binary_compressed or ascii.
void check_pcd_payload(std::istream& in, const std::string& name, const std::string& kind,
                       uint64_t points, uint64_t point_bytes, uintmax_t payload) {
  if (kind == "binary") {
    if (payload < points * point_bytes)
      throw InputError(
          fmt::format("{}: truncated: binary PCD of {} points needs {} data bytes, file has {}",
                      name, points, points * point_bytes, payload));
    check_padding(name, payload - points * point_bytes);
  } else if (kind == "binary_compressed") {
    check_compressed(in, name, points * point_bytes, payload);
  } else if (kind == "ascii") {
    uint64_t lines = 0;
    for (std::string l; std::getline(in, l);) {
      if (!l.empty() && l != "\r") ++lines;
    }
    if (lines != points)
      throw InputError(fmt::format("{}: {}: ascii PCD of {} points has {} data lines", name,
                                   lines < points ? "truncated" : "trailing data", points, lines));
  } else {
    throw InputError(fmt::format("{}: unknown PCD DATA '{}'", name, kind));
  }
}

// The bytes of one point (SIZE times COUNT over the fields), each checked.
uint64_t pcd_point_bytes(PcdHeader& h, const std::string& name) {
  const auto& fields = h["FIELDS"];
  const auto& sizes = h["SIZE"];
  std::vector<std::string> counts =
      h.count("COUNT") ? h["COUNT"] : std::vector<std::string>(fields.size(), "1");
  if (sizes.size() != fields.size() || counts.size() != fields.size())
    throw InputError(fmt::format("{}: PCD header: FIELDS, SIZE and COUNT differ in length", name));
  uint64_t point_bytes = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const uint64_t size = header_number(name, "SIZE", sizes[i]);
    const uint64_t count = header_number(name, "COUNT", counts[i]);
    if (size != 1 && size != 2 && size != 4 && size != 8)
      throw InputError(fmt::format("{}: PCD field '{}' has SIZE {} (1, 2, 4 or 8 bytes)", name,
                                   fields[i], size));
    if (count == 0 || count > kMaxFieldCount)
      throw InputError(fmt::format("{}: PCD field '{}' has COUNT {} (1 to {})", name, fields[i],
                                   count, kMaxFieldCount));
    point_bytes += size * count;
  }
  return point_bytes;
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

}  // namespace

void check_pcd_header(std::istream& in, const std::string& name, uintmax_t file_size) {
  size_t header_bytes = 0;
  PcdHeader h = read_pcd_header(in, name, &header_bytes);
  const auto& fields = h["FIELDS"];
  for (const char* f : {"x", "y", "z"}) {
    if (std::find(fields.begin(), fields.end(), f) == fields.end())
      throw InputError(
          fmt::format("{}: PCD has no field '{}' (fields: {})", name, f, fmt::join(fields, " ")));
  }
  const auto num = [&](const char* key) -> uint64_t {
    if (!h.count(key) || h[key].empty())
      throw InputError(fmt::format("{}: PCD header has no {}", name, key));
    return header_number(name, key, h[key][0]);
  };
  const uint64_t width = num("WIDTH"), height = num("HEIGHT");
  const uint64_t points = h.count("POINTS") ? num("POINTS") : width * height;
  if (points == 0 || width * height != points)
    throw InputError(
        fmt::format("{}: PCD header says {} x {} but {} points", name, width, height, points));
  const auto& data_kind = h["DATA"];
  if (data_kind.empty())
    throw InputError(fmt::format("{}: PCD header has an empty DATA line", name));
  const uint64_t point_bytes = pcd_point_bytes(h, name);
  const uintmax_t payload = file_size - std::min<uintmax_t>(file_size, header_bytes);
  check_pcd_payload(in, name, data_kind[0], points, point_bytes, payload);
}

/// The format, known property types, and element counts the payload can hold (binary: the rows'
/// bytes, lists counted at their length byte; ascii: a line of at least 2 bytes per row).
void check_ply_header(std::istream& in, const std::string& name, uintmax_t file_size) {
  std::string line, format;
  size_t header_bytes = 0;
  uint64_t rows = 0, bytes = 0, row_bytes = 0, count = 0;
  const auto close_element = [&] { bytes += count * row_bytes; };
  bool end = false;
  for (int n = 0; n < 1000 && !end && header_line(in, line, name); ++n) {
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
        throw InputError(fmt::format("{}: PLY element '{}' has count '{}' (0 to {})", name, a, b,
                                     kMaxHeaderCount));
      count = *k;
      rows += count;
      row_bytes = 0;
    } else if (key == "property") {
      const bool list = a == "list";
      const int size = ply_type_bytes(a == "list" ? b : a);
      if (size == 0 || (list && ply_type_bytes(c) == 0))
        throw InputError(fmt::format("{}: PLY property '{}': unknown type", name, line));
      row_bytes += static_cast<uint64_t>(size);  // a list: its length field at least
    } else if (key == "end_header") {
      end = true;
    }
  }
  close_element();
  if (!end) throw InputError(fmt::format("{}: PLY header has no end_header", name));
  const uintmax_t payload = file_size - std::min<uintmax_t>(file_size, header_bytes);
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    throw InputError(fmt::format("{}: PLY format '{}' (ascii or binary)", name, format));
  if (ascii ? 2 * rows > payload : bytes > payload)
    throw InputError(
        fmt::format("{}: truncated: the PLY header's elements need {} bytes, the file has {}", name,
                    ascii ? 2 * rows : bytes, payload));
}

}  // namespace afford::perception
