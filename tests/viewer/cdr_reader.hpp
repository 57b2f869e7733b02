#pragma once
// A reader of the viewer's plain-CDR foxglove::FrameTransforms, written apart from the viewer's
// writer (the Node.js test decodes them with Foxglove's own decoder; this one lets C++ tests check
// the numbers).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace afford::test {

struct ReadTransform {
  uint32_t sec = 0, nsec = 0;
  std::string parent, child;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
};

class CdrReader {
 public:
  explicit CdrReader(const std::string& b) : b_(b) {
    if (b.size() < 4 || b[1] != 1) throw std::runtime_error("not little-endian plain CDR");
  }
  template <class T>
  T get() {
    at_ += (sizeof(T) - at_ % sizeof(T)) % sizeof(T);
    if (kHeader + at_ + sizeof(T) > b_.size()) throw std::runtime_error("CDR: short");
    T v;
    std::memcpy(&v, b_.data() + kHeader + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = get<uint32_t>();
    if (n == 0 || kHeader + at_ + n > b_.size()) throw std::runtime_error("CDR: bad string");
    std::string s(b_.data() + kHeader + at_, n - 1);
    at_ += n;
    return s;
  }

 private:
  static constexpr std::size_t kHeader = 4;
  const std::string& b_;
  std::size_t at_ = 0;
};

inline std::vector<ReadTransform> read_frame_transforms(const std::string& cdr) {
  CdrReader r(cdr);
  std::vector<ReadTransform> out(r.get<uint32_t>());
  for (auto& t : out) {
    t.sec = r.get<uint32_t>();
    t.nsec = r.get<uint32_t>();
    t.parent = r.str();
    t.child = r.str();
    const double x = r.get<double>(), y = r.get<double>(), z = r.get<double>();
    const double qx = r.get<double>(), qy = r.get<double>(), qz = r.get<double>(),
                 qw = r.get<double>();
    t.X.translation() = Eigen::Vector3d(x, y, z);
    t.X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  }
  return out;
}

}  // namespace afford::test
