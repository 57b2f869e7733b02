#include <afford/reachability/grid.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace afford::reachability {
namespace {

constexpr double kQuarterPi = M_PI / 4;
// A map larger than this is refused: 4 GiB of one-byte cells would not "fit easily in memory".
constexpr uint64_t kMaxCells = 4ull << 30;
// Grid bounds (m, stance frame) beyond this are refused: 50 m is far past any robot's reach.
constexpr double kMaxBoundM = 50.0;

// Cube faces: the dominant axis k and its sign; (u, v) are the other two axes in cyclic order.
struct Face {
  int k;
  double sign;
};

// atan on [-1, 1] within 1e-5 rad (Abramowitz and Stegun 4.4.49). Binning needs consistency, not
// libm's last bit: generation and queries use the same function, and 1e-5 rad is nothing against
// an 18-degree cell. About 4x faster than std::atan, which dominated a single-pose query.
inline double atan_unit(double x) {
  const double x2 = x * x;
  return x *
         (0.9998660 + x2 * (-0.3302995 + x2 * (0.1801410 + x2 * (-0.0851330 + x2 * 0.0208351))));
}

// atan2 from atan_unit by octant: the same accuracy over (-pi, pi].
inline double atan2_fast(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax == 0 && ay == 0) return 0.0;
  double a = ay <= ax ? atan_unit(ay / ax) : M_PI / 2 - atan_unit(ax / ay);
  if (x < 0) a = M_PI - a;
  return y < 0 ? -a : a;
}

inline int face_id(int k, double sign) {
  return 2 * k + (sign < 0 ? 1 : 0);
}

// A reference direction perpendicular to each face's normal, for the twist angle.
inline Eigen::Vector3d face_reference(int k) {
  return Eigen::Vector3d::Unit((k + 1) % 3);
}

}  // namespace

void GridSpec::validate() const {
  if (!min_m.allFinite() || !max_m.allFinite() || !std::isfinite(cell_m)) {
    throw std::invalid_argument("reachability grid: non-finite bounds or cell size");
  }
  if ((max_m.array() <= min_m.array()).any()) {
    throw std::invalid_argument("reachability grid: every max bound must exceed its min bound");
  }
  if (cell_m < 0.005 || cell_m > 1.0) {
    throw std::invalid_argument(
        fmt::format("reachability grid: cell size {} m is outside [0.005, 1] m", cell_m));
  }
  // A humanoid's maps span its reach (~2 m); bounds beyond kMaxBoundM are a corrupted header, and
  // an axis narrower than a cell has no cell at all.
  if ((min_m.array().abs() > kMaxBoundM).any() || (max_m.array().abs() > kMaxBoundM).any()) {
    throw std::invalid_argument(
        fmt::format("reachability grid: bounds beyond +-{} m of the stance", kMaxBoundM));
  }
  if (((max_m - min_m).array() < cell_m).any()) {
    throw std::invalid_argument(
        fmt::format("reachability grid: an axis narrower than the {} m cell (extent {:.3g} x "
                    "{:.3g} x {:.3g} m)",
                    cell_m, max_m.x() - min_m.x(), max_m.y() - min_m.y(), max_m.z() - min_m.z()));
  }
  if (dir_per_face < 1 || dir_per_face > 64 || twist_bins < 1 || twist_bins > 360) {
    throw std::invalid_argument(
        "reachability grid: orientation bins out of range (1..64 per face, 1..360 twist)");
  }
  const Grid g(*this);
  if (g.size() > kMaxCells) {
    throw std::invalid_argument(
        fmt::format("reachability grid: {} cells exceed the limit of {}", g.size(), kMaxCells));
  }
}

bool GridSpec::operator==(const GridSpec& o) const {
  return min_m == o.min_m && max_m == o.max_m && cell_m == o.cell_m &&
         dir_per_face == o.dir_per_face && twist_bins == o.twist_bins;
}

Grid::Grid(const GridSpec& s) : spec_(s) {
  nx_ = static_cast<int>(std::ceil((s.max_m.x() - s.min_m.x()) / s.cell_m - 1e-9));
  ny_ = static_cast<int>(std::ceil((s.max_m.y() - s.min_m.y()) / s.cell_m - 1e-9));
  nz_ = static_cast<int>(std::ceil((s.max_m.z() - s.min_m.z()) / s.cell_m - 1e-9));
  n_orient_ = 6 * s.dir_per_face * s.dir_per_face * s.twist_bins;
  size_ = static_cast<uint64_t>(nx_) * static_cast<uint64_t>(ny_) * static_cast<uint64_t>(nz_) *
          static_cast<uint64_t>(n_orient_);
}

int64_t Grid::position_index(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d r = (p - spec_.min_m) / spec_.cell_m;
  if (!(r.x() >= 0 && r.y() >= 0 && r.z() >= 0)) return -1;  // also rejects NaN
  const auto ix = static_cast<int64_t>(r.x()), iy = static_cast<int64_t>(r.y()),
             iz = static_cast<int64_t>(r.z());
  if (ix >= nx_ || iy >= ny_ || iz >= nz_) return -1;
  return (ix * ny_ + iy) * nz_ + iz;
}

int Grid::orientation_index(const Eigen::Matrix3d& R) const {
  const Eigen::Vector3d d = R.col(2);
  int k = 0;
  if (std::abs(d.y()) > std::abs(d[k])) k = 1;
  if (std::abs(d.z()) > std::abs(d[k])) k = 2;
  const double sign = d[k] < 0 ? -1.0 : 1.0;
  const int u = (k + 1) % 3, v = (k + 2) % 3;
  const double inv = 1.0 / std::abs(d[k]);
  const double a = atan_unit(std::clamp(d[u] * inv, -1.0, 1.0)),
               b = atan_unit(std::clamp(d[v] * inv, -1.0, 1.0));
  const int n = spec_.dir_per_face;
  const int iu = std::min(n - 1, static_cast<int>((a + kQuarterPi) / (2 * kQuarterPi) * n));
  const int iv = std::min(n - 1, static_cast<int>((b + kQuarterPi) / (2 * kQuarterPi) * n));
  // Twist: the TCP x axis against the face's reference projected onto the plane normal to d.
  Eigen::Vector3d ref = face_reference(k);
  ref = (ref - ref.dot(d) * d).normalized();
  const Eigen::Vector3d x = R.col(0);
  const double twist = atan2_fast(d.cross(ref).dot(x), ref.dot(x));  // (-pi, pi]
  const int m = spec_.twist_bins;
  const int it = std::min(m - 1, static_cast<int>((twist + M_PI) / (2 * M_PI) * m));
  return ((face_id(k, sign) * n + iu) * n + iv) * m + it;
}

Eigen::Vector3d Grid::position_center(int64_t p) const {
  const int64_t iz = p % nz_, iy = (p / nz_) % ny_, ix = p / (static_cast<int64_t>(ny_) * nz_);
  return spec_.min_m + spec_.cell_m * Eigen::Vector3d(static_cast<double>(ix) + 0.5,
                                                      static_cast<double>(iy) + 0.5,
                                                      static_cast<double>(iz) + 0.5);
}

Eigen::Matrix3d Grid::orientation_center(int o) const {
  const int n = spec_.dir_per_face, m = spec_.twist_bins;
  const int it = o % m, iv = (o / m) % n, iu = (o / (m * n)) % n, f = o / (m * n * n);
  const int k = f / 2;
  const double sign = (f % 2) ? -1.0 : 1.0;
  const int u = (k + 1) % 3, v = (k + 2) % 3;
  const double a = -kQuarterPi + (iu + 0.5) * (2 * kQuarterPi) / n,
               b = -kQuarterPi + (iv + 0.5) * (2 * kQuarterPi) / n;
  Eigen::Vector3d d;
  d[k] = sign;
  d[u] = std::tan(a);
  d[v] = std::tan(b);
  d.normalize();
  Eigen::Vector3d ref = face_reference(k);
  ref = (ref - ref.dot(d) * d).normalized();
  const double twist = -M_PI + (it + 0.5) * 2 * M_PI / m;
  const Eigen::Vector3d x = std::cos(twist) * ref + std::sin(twist) * d.cross(ref);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = d.cross(x);
  R.col(2) = d;
  return R;
}

Eigen::Isometry3d Grid::cell_center(uint64_t index) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = position_center(static_cast<int64_t>(index / static_cast<uint64_t>(n_orient_)));
  X.linear() = orientation_center(static_cast<int>(index % static_cast<uint64_t>(n_orient_)));
  return X;
}

}  // namespace afford::reachability
