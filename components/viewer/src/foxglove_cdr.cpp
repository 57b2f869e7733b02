#include <afford/viewer/foxglove_cdr.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace afford::viewer {
namespace {

// Plain CDR (XCDR1), little endian: the encapsulation header, then each primitive aligned to its
// size (counted from after the header), strings as length (with the NUL), bytes, NUL; sequences as
// a count, then the elements.
class CdrWriter {
 public:
  CdrWriter() { out_.assign({'\0', '\x01', '\0', '\0'}); }  // CDR_LE
  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void put(const std::string& s) {
    put(static_cast<uint32_t>(s.size() + 1));
    out_.append(s);
    out_.push_back('\0');
  }
  void bytes(const char* data, std::size_t n) {
    put(static_cast<uint32_t>(n));
    out_.append(data, n);
  }
  std::string take() { return std::move(out_); }

 private:
  void align(std::size_t n) {
    const std::size_t at = out_.size() - kHeader;
    out_.append((n - at % n) % n, '\0');
  }
  static constexpr std::size_t kHeader = 4;
  std::string out_;
};

// foxglove::Time, Vector3, Quaternion, Pose, as the IDL below declares them.
void put_time(CdrWriter& w, const msg::Time& t) {
  w.put(static_cast<uint32_t>(t.sec() < 0 ? 0 : t.sec()));
  w.put(t.nanosec());
}
void put_pose(CdrWriter& w, const msg::Pose& p) {
  w.put(p.position().x());
  w.put(p.position().y());
  w.put(p.position().z());
  w.put(p.orientation().x());
  w.put(p.orientation().y());
  w.put(p.orientation().z());
  w.put(p.orientation().w());
}
void put_transform(CdrWriter& w, const msg::Time& t, const std::string& parent,
                   const std::string& child, const msg::Pose& X_PC) {
  put_time(w, t);
  w.put(parent);
  w.put(child);
  put_pose(w, X_PC);  // translation (Vector3) then rotation (Quaternion): the same doubles
}

// The IDL Foxglove's schemas have in OMG IDL form, trimmed to what these channels use; field names
// and types are the schemas' (https://docs.foxglove.dev/docs/sdk/schemas).
std::string foxglove_idl(const char* types) {
  return std::string(R"(module foxglove {
struct Time { uint32 sec; uint32 nsec; };
struct Vector3 { double x; double y; double z; };
struct Quaternion { double x; double y; double z; double w; };
struct Pose { Vector3 position; Quaternion orientation; };
)") + types +
         "};\n";
}

// foxglove NumericType values (UNKNOWN 0, UINT8 1, ..., FLOAT32 7, FLOAT64 8).
constexpr uint32_t kUint8 = 1;
constexpr uint32_t kFloat32 = 7;
constexpr uint32_t kPointStride = 16;  // x, y, z float32 and r, g, b uint8, one byte of padding
constexpr const char* kWorldFrame = "world";
constexpr const char* kStanceFrame = "stance";

}  // namespace

const FoxgloveSchema& point_cloud_schema() {
  static const FoxgloveSchema s{"foxglove::PointCloud", foxglove_idl(R"(
enum NumericType { UNKNOWN, UINT8, INT8, UINT16, INT16, UINT32, INT32, FLOAT32, FLOAT64 };
struct PackedElementField { string name; uint32 offset; NumericType type; };
struct PointCloud {
  Time timestamp; string frame_id; Pose pose; uint32 point_stride;
  sequence<PackedElementField> fields; sequence<uint8> data;
};
)"),
                                "cdr", "omgidl"};
  return s;
}

const FoxgloveSchema& frame_transforms_schema() {
  static const FoxgloveSchema s{"foxglove::FrameTransforms", foxglove_idl(R"(
struct FrameTransform {
  Time timestamp; string parent_frame_id; string child_frame_id;
  Vector3 translation; Quaternion rotation;
};
struct FrameTransforms { sequence<FrameTransform> transforms; };
)"),
                                "cdr", "omgidl"};
  return s;
}

std::string point_cloud_cdr(const msg::PointCloud& cloud) {
  const auto& p = cloud.points();
  const auto& c = cloud.colors();
  const bool rgb = c.size() == p.size();
  std::string data;
  data.reserve(p.size() / 3 * kPointStride);
  char point[kPointStride] = {};
  for (std::size_t i = 0; i + 2 < p.size(); i += 3) {
    if (!std::isfinite(p[i]) || !std::isfinite(p[i + 1]) || !std::isfinite(p[i + 2])) continue;
    std::memcpy(point, &p[i], 3 * sizeof(float));
    if (rgb) std::memcpy(point + 12, &c[i], 3);
    data.append(point, kPointStride);
  }
  CdrWriter w;
  put_time(w, cloud.header().stamp());
  w.put(cloud.header().frame_id());
  msg::Pose identity;
  identity.orientation().w(1);
  put_pose(w, identity);
  w.put(kPointStride);
  w.put(static_cast<uint32_t>(rgb ? 6 : 3));
  const std::pair<const char*, uint32_t> fields[] = {{"x", 0},    {"y", 4},      {"z", 8},
                                                     {"red", 12}, {"green", 13}, {"blue", 14}};
  for (std::size_t k = 0; k < (rgb ? 6u : 3u); ++k) {
    w.put(std::string(fields[k].first));
    w.put(fields[k].second);
    w.put(k < 3 ? kFloat32 : kUint8);
  }
  w.bytes(data.data(), data.size());
  return w.take();
}

std::string frame_transforms_cdr(const msg::Primitives& primitives) {
  std::vector<FrameTransform> tfs;
  if (primitives.has_robot_pose())
    tfs = {{kWorldFrame, kStanceFrame, primitives.X_WS()},
           {kStanceFrame, primitives.header().frame_id(), primitives.X_SC()}};
  return frame_transforms_cdr(primitives.header().stamp(), tfs);
}

std::string frame_transforms_cdr(const msg::RobotState& state) {
  return frame_transforms_cdr(state.header().stamp(), {{kWorldFrame, kStanceFrame, state.X_WS()}});
}

std::string frame_transforms_cdr(const msg::Time& stamp, const std::vector<FrameTransform>& tfs) {
  CdrWriter w;
  w.put(static_cast<uint32_t>(tfs.size()));
  for (const auto& t : tfs) put_transform(w, stamp, t.parent, t.child, t.X_PC);
  return w.take();
}

}  // namespace afford::viewer
