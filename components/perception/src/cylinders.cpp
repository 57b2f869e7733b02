// Cylinder search in the pixels that no plane explains (see segmentation.hpp for the outline).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <afford/core/random.hpp>

#include "geometry.hpp"

namespace afford::perception {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kMaxPerComponent = 6;  // cylinders sought in one connected component (rails + posts)
constexpr int kMaxAttempts = 10;     // searches in one component, successful or not
constexpr int kMaxFailures = 5;      // consecutive rejected searches that end a component
constexpr int kScoringPoints = 600;  // points a hypothesis is scored on
constexpr int kMinIterations = 24;   // RANSAC hypotheses before adaptive termination may stop
constexpr int kGravityHypotheses = 6;  // the first hypotheses take the axis from gravity
// Points the geometric Gauss-Newton refinement uses, and the (numerically differentiated) fit
// along the rays: both converge as well on a few hundred points.
constexpr size_t kMaxRefinePoints = 1500;
constexpr size_t kMaxRayRefinePoints = 400;
constexpr size_t kMaxNormals = 4000;       // normals computed per component
constexpr double kNormalGateRadii = 0.5;   // normals are trusted to reject caps where sigma < 0.5 r
constexpr double kSnapVerticalDeg = 10.0;  // axes this close to gravity are tried along it ...
constexpr double kSnapRmsRatio = 1.05;     // ... and kept there if the fit is this good
constexpr double kExtentMarginM = 0.05;  // a point this far outside a plane's extent box is off it
constexpr int kBesidePx =
    3;  // pixels beside a cylinder's inliers that tell "in front of" from "behind"
constexpr double kMinAxisToSightDeg = 30.0;  // axes closer to the line of sight are refused
constexpr int kWindow = 2;                   // normals: (2 kWindow + 1)^2 sub-grid neighbours
constexpr int kAxisWindow = 6;  // local-axis hypotheses: neighbourhood half size (sub-grid px)
constexpr int kArcBins = 36;    // 10 degree bins of the circumference
constexpr double kFlatTestSigmas =
    3.0;  // radius above which a cylinder must fit clearly better than a plane:
constexpr double kFlatRatio = 1.1;        // ... its RMS at most plane RMS / 1.1
constexpr double kMinUnexplained = 0.05;  // share of a cylinder's inliers that no plane may explain
constexpr double kStripElongation = 4.0;  // a strip: long side >= 4 x short side ...
constexpr double kStripWidthM = 0.1;      // ... and at most 10 cm wide
constexpr double kStripFit = 1.1;         // RMS ratio cylinder / plane allowed on a strip
constexpr double kBetterFit = 1.0;  // RMS ratio cylinder / plane on a tentative plane's points
// A fold (a box's edge, which the sensor rounds) is two planes: each of two planes split at some
// angle around the axis holds this share of the inliers at least.
constexpr double kMinFoldShare = 0.15;
// ... and the test applies from a radius of this many noise sigmas: below, the arc departs from
// two planes by less than the noise (a post or a can 2 m away), and only its shape keeps it.
constexpr double kFoldTestSigmas = 8.0;
// A corner (three planes) is refused where three planes fit this much better than the fold test
// asks of two. Three planes follow a true cylinder's arc about as well as it fits itself (measured
// on the labelled mOSD scans: three-plane RMS 0.95-1.1 times the cylinder's for the cans, the mug
// and the tube), and a box's corner at half its RMS.
constexpr double kCornerRmsRatio = 0.6;
// A ray's far crossing of the cylinder (its inside) is taken only where the two crossings are
// this many noise sigmas apart.
constexpr double kInsideChordSigmas = 6.0;
// Below this many noise sigmas a cylinder's cross-section hides in the noise, and only a long
// straight run of points (a rail, a post) tells it from a patch of clutter: such a thin cylinder
// must be this long at least (the scenes' posts are 0.98 m, a chair's leg about 0.4 m).
constexpr double kThinRadiusSigmas = 2.0;
constexpr double kMinThinLengthM = 0.3;
// One object, one cylinder: a cylinder with this share of its inliers inside another's solid
// (grown by kPartBandSigmas noise sigmas) is a part of the same object. So is one attached to the
// other (depth continuous across their touching pixels, kMinTouchingPixels of them at least) with
// that share within its own diameter of the other's surface: a handle.
constexpr double kPartShare = 0.5;
constexpr double kPartBandSigmas = 3.0;
constexpr int kMinTouchingPixels = 10;
constexpr size_t kMaxPartTestPoints = 500;

struct Model {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::UnitZ();
  double r = 0;
  double residual(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = p - c;
    return (v - v.dot(a) * a).norm() - r;
  }
  Eigen::Vector3d radial(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = p - c;
    return (v - v.dot(a) * a).normalized();
  }
};

struct Point {
  Eigen::Vector3d p;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  double sigma = 0;
  bool normal_ok = false;
  int su = 0, sv = 0;
};

/// Kasa circle fit (x^2 + y^2 + D x + E y + F = 0 in least squares) of points projected along axis
/// a, relative to origin: the cylinder of that axis through them. False when no circle fits.
bool circle_across(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& a, Model* m) {
  const Eigen::Vector3d b1 = a.unitOrthogonal(), b2 = a.cross(b1);
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (const auto& p : pts) {
    const double x = (p - origin).dot(b1), y = (p - origin).dot(b2);
    const Eigen::Vector3d row(x, y, 1.0);
    AtA.noalias() += row * row.transpose();
    Atb += row * (-(x * x + y * y));
  }
  const Eigen::Vector3d def = AtA.ldlt().solve(Atb);
  const double cx = -0.5 * def[0], cy = -0.5 * def[1];
  const double r2 = cx * cx + cy * cy - def[2];
  if (!(r2 > 0) || !def.allFinite()) return false;
  m->a = a;
  m->c = origin + cx * b1 + cy * b2;
  m->r = std::sqrt(r2);
  return true;
}

/// Every k-th element so that at most `max` remain (the fits converge as well on a few thousand
/// points).
template <class T>
std::vector<T> strided(const std::vector<T>& v, size_t max) {
  if (v.size() <= max) return v;
  std::vector<T> out;
  out.reserve(max + 1);
  const double step = static_cast<double>(v.size()) / static_cast<double>(max);
  for (double x = 0; x < static_cast<double>(v.size()); x += step)
    out.push_back(v[static_cast<size_t>(x)]);
  return out;
}

/// Gauss-Newton on the geometric distance |(p - c) x a| - r over the axis tilt (2), axis shift (2)
/// and radius (1).
void refine(const std::vector<Eigen::Vector3d>& q, Model& m) {
  for (int iter = 0; iter < 6; ++iter) {
    const Eigen::Vector3d b1 = m.a.unitOrthogonal(), b2 = m.a.cross(b1);
    Eigen::Matrix<double, 5, 5> JtJ = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> Jtf = Eigen::Matrix<double, 5, 1>::Zero();
    for (const auto& p : q) {
      const Eigen::Vector3d v = p - m.c;
      const double t = v.dot(m.a);
      const Eigen::Vector3d w = v - t * m.a;
      const double d = w.norm();
      if (d < 1e-9) continue;
      const Eigen::Vector3d wh = w / d;
      const double f = d - m.r;
      Eigen::Matrix<double, 5, 1> J;
      J << -t * wh.dot(b1), -t * wh.dot(b2), -wh.dot(b1), -wh.dot(b2), -1.0;
      // JtJ is symmetric: its upper triangle only (the lower is copied after the loop).
      for (int r = 0; r < 5; ++r) {
        for (int c = r; c < 5; ++c) JtJ(r, c) += J[r] * J[c];
      }
      Jtf += J * f;
    }
    JtJ.triangularView<Eigen::StrictlyLower>() = JtJ.transpose();
    JtJ.diagonal().array() += 1e-9 + 1e-6 * JtJ.diagonal().array();  // a little damping (LM-like)
    const Eigen::Matrix<double, 5, 1> dx = JtJ.ldlt().solve(-Jtf);
    if (!dx.allFinite()) return;
    m.a = (m.a + dx[0] * b1 + dx[1] * b2).normalized();
    m.c += dx[2] * b1 + dx[3] * b2;
    m.r += dx[4];
    if (dx.norm() < 1e-6) break;
  }
}

/// Residual of one point along its ray, in units of its noise: depth sensors err along the line of
/// sight, so the maximum-likelihood cylinder minimises the range differences between the points and
/// where their rays meet the cylinder (a ray that misses counts its closest approach).
double range_residual(const Model& m, const Eigen::Vector3d& vp, const Eigen::Vector3d& p,
                      double sigma) {
  const Eigen::Vector3d d = p - vp;
  const double t_obs = d.norm();
  const Eigen::Vector3d u = d / t_obs;
  const Eigen::Vector3d o = vp - m.c;
  const Eigen::Vector3d o_p = o - o.dot(m.a) * m.a, u_p = u - u.dot(m.a) * m.a;
  const double A = u_p.squaredNorm(), B = 2.0 * o_p.dot(u_p), C = o_p.squaredNorm() - m.r * m.r;
  const double disc = B * B - 4.0 * A * C;
  if (A < 1e-12) return 0.0;
  if (disc < 0) {
    const double t = -B / (2.0 * A);  // closest approach of the ray to the axis
    return ((o_p + t * u_p).norm() - m.r) / sigma;
  }
  // The nearer crossing is the outside seen from outside; the farther one the inside of an open
  // container (a mug's inner wall seen over its rim): the observed range picks which.
  const double t_in = (-B - std::sqrt(disc)) / (2.0 * A),
               t_out = (-B + std::sqrt(disc)) / (2.0 * A);
  // Only where the two are far apart in noise: near the silhouette noise alone flips the choice.
  const bool inside =
      std::abs(t_obs - t_out) < std::abs(t_obs - t_in) && t_out - t_in > kInsideChordSigmas * sigma;
  const double t_hit = inside ? t_out : t_in;
  return (t_obs - t_hit) / sigma;
}

/// Gauss-Newton (numeric Jacobian) on range_residual over the same five parameters as refine().
/// With fixed_axis, only the axis position and the radius move. Returns the RMS residual (sigmas).
double refine_along_rays(const std::vector<Eigen::Vector3d>& q, const std::vector<double>& sigma,
                         const Eigen::Vector3d& vp, Model& m, bool fixed_axis = false) {
  constexpr double kStep = 1e-6;
  for (int iter = 0; iter < 6; ++iter) {
    const Eigen::Vector3d b1 = m.a.unitOrthogonal(), b2 = m.a.cross(b1);
    const auto moved = [&](int k, double h) {
      Model x = m;
      if (k == 0) x.a = (m.a + h * b1).normalized();
      if (k == 1) x.a = (m.a + h * b2).normalized();
      if (k == 2) x.c = m.c + h * b1;
      if (k == 3) x.c = m.c + h * b2;
      if (k == 4) x.r = m.r + h;
      return x;
    };
    Model mk[5];
    for (int k = 0; k < 5; ++k) mk[k] = moved(k, kStep);
    const int k0 = fixed_axis ? 2 : 0;
    Eigen::Matrix<double, 5, 5> JtJ = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> Jtf = Eigen::Matrix<double, 5, 1>::Zero();
    for (size_t i = 0; i < q.size(); ++i) {
      const double f = range_residual(m, vp, q[i], sigma[i]);
      Eigen::Matrix<double, 5, 1> J;
      for (int k = 0; k < 5; ++k)
        J[k] = k < k0 ? 0.0 : (range_residual(mk[k], vp, q[i], sigma[i]) - f) / kStep;
      JtJ.noalias() += J * J.transpose();
      Jtf += J * f;
    }
    JtJ.diagonal().array() += 1e-9 + 1e-4 * JtJ.diagonal().array();
    const Eigen::Matrix<double, 5, 1> dx = JtJ.ldlt().solve(-Jtf);
    if (!dx.allFinite()) break;
    Model next = m;
    next.a = (m.a + dx[0] * b1 + dx[1] * b2).normalized();
    next.c = m.c + dx[2] * b1 + dx[3] * b2;
    next.r = m.r + dx[4];
    if (!(next.r > 0)) break;
    m = next;
    if (dx.norm() < 1e-6) break;
  }
  double sq = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    const double f = range_residual(m, vp, q[i], sigma[i]);
    sq += f * f;
  }
  return q.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(q.size()));
}

// The full-resolution inliers of a cylinder hypothesis: pixel indices and points.
struct Inliers {
  std::vector<size_t> pixels;  // row-major order, so sorted
  std::vector<Eigen::Vector3d> points;
};

// A connected component's pixels that may be a cylinder's inliers (parallel arrays, row-major).
struct ComponentPixels {
  std::vector<size_t> pixel;       // index in the image
  std::vector<Eigen::Vector3d> p;  // its point
  std::vector<double> band;        // its inlier band (m)
  std::vector<int> sub;            // its sub-grid cell
};

// The verdicts of evaluate() that depend on the inliers alone, not on the model refined between
// its two calls; empty until computed.
struct InlierVerdicts {
  std::optional<std::pair<int, int>> on_plane_unexplained;  // counts of explained_by_planes
  std::optional<bool> through_gap;
};

// A cylinder accepted: its model and its inliers.
struct Found {
  Model m;
  Inliers in;
};

// The p-th percentile of v (reorders v).
double percentile(std::vector<double>& v, int p) {
  const auto nth = v.begin() + static_cast<std::ptrdiff_t>(v.size() * static_cast<size_t>(p) / 100);
  std::nth_element(v.begin(), nth, v.end());
  return *nth;
}

// The inliers of a and b (disjoint: a pixel is one cylinder's), still in row-major order.
Inliers united(const Inliers& a, const Inliers& b) {
  Inliers u;
  u.pixels.reserve(a.pixels.size() + b.pixels.size());
  u.points.reserve(u.pixels.capacity());
  size_t i = 0, j = 0;
  while (i < a.pixels.size() || j < b.pixels.size()) {
    const bool from_a = j == b.pixels.size() || (i < a.pixels.size() && a.pixels[i] < b.pixels[j]);
    const Inliers& src = from_a ? a : b;
    size_t& k = from_a ? i : j;
    u.pixels.push_back(src.pixels[k]);
    u.points.push_back(src.points[k]);
    ++k;
  }
  return u;
}

// How a cylinder's inliers relate to the planes found before it.
struct PlaneVerdict {
  bool beats_planes = true;  // fits the planes' points it takes better (or is no plane's)
  bool took_plane = false;   // it replaces a tentative plane it fits better
};

// The band around a cylinder a sub-grid point counts as an inlier in (m).
double band(const Point& q) {
  return std::clamp(2.0 * q.sigma, 0.003, 0.02);
}

// The bin of the circumference of a point at (along_x, along_y) from the axis in the cylinder's
// frame (x towards the sensor).
int arc_bin(double along_x, double along_y) {
  const double ang = std::atan2(along_y, along_x);
  return std::clamp(static_cast<int>((ang + std::numbers::pi) / (2 * std::numbers::pi) * kArcBins),
                    0, kArcBins - 1);
}

// The RMS distance of points to their best plane, from their moments.
double plane_rms(const Moments& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m.covariance(), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues()[0]));
}

// Along the line of sight a cylinder is barely observable (and strips seen in depth look like one).
bool end_on(const Model& m, const Eigen::Vector3d& vp) {
  return std::abs(m.a.dot((m.c - vp).normalized())) > std::cos(kMinAxisToSightDeg * kDeg);
}

// The search of one call of find_cylinders: its inputs, the sub-grid, and the state carried from
// one component to the next (the random stream, the count found). Each stage is a member.
class CylinderSearch {
 public:
  CylinderSearch(const Cloud& cloud, const Eigen::Vector3d& up, const std::vector<uint8_t>& valid,
                 const std::vector<float>& range, std::vector<int32_t>& label,
                 std::vector<Primitive>& prims, const std::vector<bool>& tentative,
                 const SegmentationParams& P, std::vector<int32_t>& comp,
                 std::vector<int32_t>& queue)
      : cloud_(cloud),
        up_(up),
        valid_(valid),
        range_(range),
        label_(label),
        prims_(prims),
        tentative_(tentative),
        P_(P),
        comp_(comp),
        queue_(queue),
        W_(static_cast<int>(cloud.width)),
        H_(static_cast<int>(cloud.height)),
        // Components and normals on a sub-grid of about 320 px width: as good for finding, 4x
        // cheaper.
        s_(std::max(1, static_cast<int>(std::lround(W_ / 320.0)))),
        SW_((W_ + s_ - 1) / s_),
        SH_((H_ + s_ - 1) / s_),
        vp_(cloud.viewpoint_S.cast<double>()),
        n_planes_(static_cast<int>(prims.size())),
        // A component with fewer sub-grid points cannot hold min_cylinder_points full-resolution
        // inliers.
        min_sub_(std::max(12, P.min_cylinder_points / (2 * s_ * s_))),
        rng_(SplitMix64::for_item(P.seed, 0x5eed)),
        member_of_(static_cast<size_t>(SW_) * SH_, -1) {}

  void run() {
    const auto components = connected_components();
    for (int k : by_size(components)) {
      if (found_ >= P_.max_cylinders) break;
      search(k, components[k]);
    }
    merge_parts();
  }

 private:
  size_t full(int su, int sv) const {
    return static_cast<size_t>(sv * s_) * W_ + static_cast<size_t>(su * s_);
  }
  bool residual(size_t i) const {
    return valid_[i] && (label_[i] < 0 || (label_[i] < n_planes_ && tentative_[label_[i]]));
  }
  bool in_component(int nu, int nv, int k) const {
    return nu >= 0 && nv >= 0 && nu < SW_ && nv < SH_ && comp_[nv * SW_ + nu] == k;
  }

  // Connected components of the residual sub-grid points (8-neighbours, continuous in range).
  std::vector<std::vector<int>> connected_components() {
    comp_.assign(static_cast<size_t>(SW_) * SH_, -1);
    std::vector<std::vector<int>> components;
    for (int start = 0; start < SW_ * SH_; ++start) {
      if (comp_[start] >= 0 || !residual(full(start % SW_, start / SW_))) continue;
      const int id = static_cast<int>(components.size());
      components.emplace_back();
      grow(start, id, components.back());
    }
    return components;
  }

  void grow(int start, int id, std::vector<int>& members) {
    queue_.clear();
    queue_.push_back(start);
    comp_[start] = id;
    for (size_t qi = 0; qi < queue_.size(); ++qi) {
      const int k = queue_[qi];
      members.push_back(k);
      const int su = k % SW_, sv = k / SW_;
      const float ra = range_[full(su, sv)];
      const float jump = 0.03f * ra * s_ + 3.0f * static_cast<float>(P_.sigma(ra));
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int nu = su + du, nv = sv + dv;
          if ((du == 0 && dv == 0) || nu < 0 || nv < 0 || nu >= SW_ || nv >= SH_) continue;
          const int nk = nv * SW_ + nu;
          const size_t fi = full(nu, nv);
          if (comp_[nk] >= 0 || !residual(fi) || std::abs(range_[fi] - ra) > jump) continue;
          comp_[nk] = id;
          queue_.push_back(nk);
        }
      }
    }
  }

  // The components big enough to hold a cylinder, biggest first.
  std::vector<int> by_size(const std::vector<std::vector<int>>& components) const {
    std::vector<int> order;
    for (int k = 0; k < static_cast<int>(components.size()); ++k) {
      if (static_cast<int>(components[k].size()) >= min_sub_) order.push_back(k);
    }
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return components[a].size() > components[b].size(); });
    return order;
  }

  // The found planes (not the tentative ones) that may hold a point within radius_m of centre: near
  // it and with their extent box around it (so the per-point test looks at a few planes, not all).
  std::vector<int> planes_near(const Eigen::Vector3d& centre, double radius_m) const {
    std::vector<int> near;
    for (int pi = 0; pi < n_planes_; ++pi) {
      if (tentative_[pi]) continue;
      const Primitive& pl = prims_[pi];
      // A point within radius_m lies at most this far from the plane when it is on it (+1 um for
      // the float ranges its sigma comes from).
      const double reach =
          radius_m + 1e-6 + 2.0 * P_.inlier_sigmas * P_.sigma((centre - vp_).norm() + radius_m);
      if (std::abs(pl.normal_S.dot(centre) + pl.offset_m) > reach) continue;
      const Eigen::Vector3d l = pl.X_SP.inverse() * centre;
      if (std::abs(l.x()) <= 0.5 * pl.extent_m.x() + kExtentMarginM + radius_m &&
          std::abs(l.y()) <= 0.5 * pl.extent_m.y() + kExtentMarginM + radius_m)
        near.push_back(pi);
    }
    return near;
  }

  // On (near and within the extent of) one of the planes `near` (indices into prims_).
  bool on_found_plane(const Eigen::Vector3d& p, double sigma, const std::vector<int>& near) const {
    for (int pi : near) {
      const Primitive& pl = prims_[pi];
      if (std::abs(pl.normal_S.dot(p) + pl.offset_m) > 2.0 * P_.inlier_sigmas * sigma) continue;
      const Eigen::Vector3d l = pl.X_SP.inverse() * p;
      if (std::abs(l.x()) <= 0.5 * pl.extent_m.x() + kExtentMarginM &&
          std::abs(l.y()) <= 0.5 * pl.extent_m.y() + kExtentMarginM) {
        return true;
      }
    }
    return false;
  }

  // The component's sub-grid points, with member_of_ pointing into them.
  std::vector<Point> points_of(const std::vector<int>& members) {
    std::vector<Point> cp(members.size());
    for (size_t m = 0; m < members.size(); ++m) {
      const int su = members[m] % SW_, sv = members[m] / SW_;
      const size_t fi = full(su, sv);
      cp[m].p = cloud_.points_S[fi].cast<double>();
      cp[m].sigma = P_.sigma(range_[fi]);
      cp[m].su = su;
      cp[m].sv = sv;
      member_of_[members[m]] = static_cast<int>(m);
    }
    return cp;
  }

  // Normals from the component's own neighbours (other surfaces never bleed in); on big
  // components for a subset (the two-point hypotheses only need some).
  void estimate_normals(std::vector<Point>& cp, int k) const {
    const size_t normal_step = std::max<size_t>(1, cp.size() / kMaxNormals);
    for (size_t qi = 0; qi < cp.size(); qi += normal_step) {
      auto& q = cp[qi];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
      int n = 0;
      for (int dv = -kWindow; dv <= kWindow; ++dv) {
        for (int du = -kWindow; du <= kWindow; ++du) {
          const int nu = q.su + du, nv = q.sv + dv;
          if (!in_component(nu, nv, k)) continue;
          const Eigen::Vector3d d = cp[member_of_[nv * SW_ + nu]].p - q.p;
          sum += d;
          ss.noalias() += d * d.transpose();
          ++n;
        }
      }
      if (n < 6) continue;
      const Eigen::Vector3d mean = sum / n;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(ss / n - mean * mean.transpose());
      q.n = es.eigenvectors().col(0);
      if (q.n.dot(vp_ - q.p) < 0) q.n = -q.n;
      q.normal_ok = true;
    }
  }

  // Up to kMaxPerComponent cylinders in one component, each search on what the previous ones do
  // not explain.
  void search(int k, const std::vector<int>& members) {
    std::vector<Point> cp = points_of(members);
    estimate_normals(cp, k);
    const ComponentPixels px = pixels_of(members, k);
    std::vector<int> active(cp.size());
    for (size_t m = 0; m < cp.size(); ++m) active[m] = static_cast<int>(m);
    int in_component = 0, failures = 0;
    for (int attempt = 0; attempt < kMaxAttempts && in_component < kMaxPerComponent &&
                          failures < kMaxFailures && static_cast<int>(active.size()) >= min_sub_;
         ++attempt) {
      const std::vector<int> scoring = scoring_subset(active);
      Model m;
      if (!best_model(cp, active, scoring, k, &m)) break;
      if (!promising(m, cp, active, scoring)) {
        if (!drop_explained(m, cp, active)) break;
        ++failures;
        continue;
      }
      const Inliers in = refine_on_pixels(cp, active, px, m);
      if (accept(m, in)) {
        ++in_component;
        failures = 0;
      } else {
        ++failures;
      }
      if (!drop_explained(m, cp, active)) break;
      if (found_ >= P_.max_cylinders) break;
    }
    for (int mbr : members) member_of_[mbr] = -1;
  }

  // Score on a fixed random subset.
  std::vector<int> scoring_subset(const std::vector<int>& active) {
    std::vector<int> scoring = active;
    if (static_cast<int>(scoring.size()) > kScoringPoints) {
      for (int i = 0; i < kScoringPoints; ++i)
        std::swap(scoring[i], scoring[i + rng_.below(scoring.size() - i)]);
      scoring.resize(kScoringPoints);
    }
    return scoring;
  }

  // Continue with what the cylinder m does not explain; false when it explains nothing.
  static bool drop_explained(const Model& m, const std::vector<Point>& cp,
                             std::vector<int>& active) {
    std::vector<int> rest;
    for (int idx : active) {
      if (std::abs(m.residual(cp[idx].p)) > band(cp[idx])) rest.push_back(idx);
    }
    if (rest.size() == active.size()) return false;
    active.swap(rest);
    return true;
  }

  // The truncated squared residuals of the scoring points, and their inliers.
  static double cost(const Model& m, const std::vector<Point>& cp, const std::vector<int>& scoring,
                     int* inliers) {
    double c = 0;
    for (int idx : scoring) {
      const Point& q = cp[idx];
      const double b = band(q);
      double e = std::abs(m.residual(q.p));
      // Where normals are trustworthy (noise well below the radius), they must be radial.
      if (e < b && q.normal_ok && q.sigma < kNormalGateRadii * m.r &&
          std::abs(q.n.dot(m.radial(q.p))) < 0.8)
        e = b;
      c += std::min(e * e, b * b);
      *inliers += e < b ? 1 : 0;
    }
    return c;
  }

  // RANSAC over three kinds of hypotheses, with adaptive termination; false when none was made.
  bool best_model(const std::vector<Point>& cp, const std::vector<int>& active,
                  const std::vector<int>& scoring, int k, Model* best) {
    double best_cost = std::numeric_limits<double>::infinity();
    int needed = P_.ransac_iterations;
    for (int it = 0; it < P_.ransac_iterations; ++it) {
      Model m;
      if (!hypothesis(it, cp, active, scoring, k, &m)) continue;
      if (!(m.r >= P_.min_radius_m && m.r <= P_.max_radius_m)) continue;
      int inliers = 0;
      const double c = cost(m, cp, scoring, &inliers);
      if (c < best_cost) {
        best_cost = c;
        *best = m;
        // Stop once a better model is unlikely (99%) to be drawn: two-point samples of inlier
        // ratio w.
        const double w = static_cast<double>(inliers) / static_cast<double>(scoring.size());
        needed = w >= 1.0 ? 0 : static_cast<int>(std::ceil(std::log(0.01) / std::log(1.0 - w * w)));
      }
      if (it >= kMinIterations && it >= needed) break;
    }
    return std::isfinite(best_cost);
  }

  bool hypothesis(int it, const std::vector<Point>& cp, const std::vector<int>& active,
                  const std::vector<int>& scoring, int k, Model* m) {
    if (it < kGravityHypotheses) {
      if (it % 2 == 1) return false;
      return along_gravity(it, cp, scoring, m);
    }
    if (it % 2 == 0) return from_two_normals(cp, active, m);
    return along_local_axis(cp, active, k, m);
  }

  // The axis along gravity (a standing can, a post): a circle fit across it of a random half of
  // the points. Man-made cylinders are mostly vertical.
  bool along_gravity(int it, const std::vector<Point>& cp, const std::vector<int>& scoring,
                     Model* m) {
    nb_.clear();
    for (int idx : scoring) {
      if (it == 0 || rng_.uniform() >= 0.5) nb_.push_back(cp[idx].p);
    }
    return circle_across(nb_, cp[scoring[0]].p, up_, m);
  }

  // Two points with normals: the axis is normal to both normals.
  bool from_two_normals(const std::vector<Point>& cp, const std::vector<int>& active, Model* m) {
    const Point& A = cp[active[rng_.below(active.size())]];
    const Point& B = cp[active[rng_.below(active.size())]];
    if (!A.normal_ok || !B.normal_ok) return false;
    Eigen::Vector3d a = A.n.cross(B.n);
    if (a.norm() < 0.2) return false;
    a.normalize();
    const Eigen::Vector3d mi = (A.n - A.n.dot(a) * a).normalized(),
                          mj = (B.n - B.n.dot(a) * a).normalized();
    Eigen::Vector3d w = B.p - A.p;
    w -= w.dot(a) * a;
    Eigen::Matrix<double, 3, 2> M;
    M << mi, -mj;
    const Eigen::Matrix2d MtM = M.transpose() * M;
    if (std::abs(MtM.determinant()) < 1e-9) return false;
    const Eigen::Vector2d ts = MtM.inverse() * (M.transpose() * w);
    if (ts[0] >= 0 || ts[1] >= 0) return false;  // the axis lies behind a convex surface
    m->a = a;
    m->c = A.p + ts[0] * mi;
    m->r = 0.5 * (std::abs(ts[0]) + std::abs(ts[1]));
    return std::abs(std::abs(ts[0]) - std::abs(ts[1])) <= 0.3 * m->r + 2 * band(A);
  }

  // A local axis: the long direction of an elongated neighbourhood, and a circle fit across it.
  bool along_local_axis(const std::vector<Point>& cp, const std::vector<int>& active, int k,
                        Model* m) {
    const Point& A = cp[active[rng_.below(active.size())]];
    nb_.clear();
    for (int dv = -kAxisWindow; dv <= kAxisWindow; ++dv) {
      for (int du = -kAxisWindow; du <= kAxisWindow; ++du) {
        const int nu = A.su + du, nv = A.sv + dv;
        if (in_component(nu, nv, k)) nb_.push_back(cp[member_of_[nv * SW_ + nu]].p);
      }
    }
    if (nb_.size() < 12) return false;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : nb_) mean += p;
    mean /= static_cast<double>(nb_.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& p : nb_) C.noalias() += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(C);
    if (es.eigenvalues()[2] < 6.0 * es.eigenvalues()[1]) return false;
    if (!circle_across(nb_, mean, es.eigenvectors().col(2), m)) return false;
    return (m->c - vp_).norm() >= (A.p - vp_).norm();  // the axis must lie behind the surface
  }

  // Cheap checks on the scoring points before the refinement: enough inliers, not end-on, not
  // lying on a plane that was found.
  bool promising(const Model& best, const std::vector<Point>& cp, const std::vector<int>& active,
                 const std::vector<int>& scoring) const {
    std::vector<const Point*> in;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int idx : scoring) {
      if (std::abs(best.residual(cp[idx].p)) >= band(cp[idx])) continue;
      in.push_back(&cp[idx]);
      centre += cp[idx].p;
    }
    const int n_in = static_cast<int>(in.size());
    int n_on_plane = 0;
    if (n_in > 0) {
      centre /= n_in;
      double radius_sq = 0;
      for (const Point* q : in) radius_sq = std::max(radius_sq, (q->p - centre).squaredNorm());
      const std::vector<int> near = planes_near(centre, std::sqrt(radius_sq));
      for (const Point* q : in) n_on_plane += on_found_plane(q->p, q->sigma, near) ? 1 : 0;
    }
    const double scale =
        static_cast<double>(active.size()) / static_cast<double>(scoring.size()) * s_ * s_;
    return !(n_in * scale < P_.min_cylinder_points || 2 * n_on_plane > n_in || end_on(best, vp_));
  }

  // The component's full-resolution pixels that no plane took (its candidates for every model tried
  // on it), in row-major order, with their points and inlier bands: gathered once per component.
  ComponentPixels pixels_of(const std::vector<int>& members, int k) const {
    std::vector<int> by_row = members;
    std::sort(by_row.begin(), by_row.end());
    ComponentPixels px;
    for (size_t a = 0, b = 0; a < by_row.size(); a = b) {
      const int sv = by_row[a] / SW_;
      while (b < by_row.size() && by_row[b] / SW_ == sv) ++b;
      for (int v = sv * s_; v < std::min(H_, sv * s_ + s_); ++v) {
        for (size_t c = a; c < b; ++c) {
          const int su = by_row[c] % SW_;
          for (int u = su * s_; u < std::min(W_, su * s_ + s_); ++u) {
            const size_t i = static_cast<size_t>(v) * W_ + u;
            if (!residual(i) || comp_[sv * SW_ + su] != k) continue;
            px.pixel.push_back(i);
            px.p.push_back(cloud_.points_S[i].cast<double>());
            px.band.push_back(std::max(2.5 * P_.sigma(range_[i]), 0.003));
            px.sub.push_back(sv * SW_ + su);
          }
        }
      }
    }
    return px;
  }

  // Refine on the component's pixels within the active points' box, re-selecting inliers (two
  // rounds); they come out in row-major order.
  Inliers refine_on_pixels(const std::vector<Point>& cp, const std::vector<int>& active,
                           const ComponentPixels& px, Model& m) const {
    int u0 = SW_, v0 = SH_, u1 = 0, v1 = 0;
    for (int idx : active) {
      u0 = std::min(u0, cp[idx].su);
      v0 = std::min(v0, cp[idx].sv);
      u1 = std::max(u1, cp[idx].su);
      v1 = std::max(v1, cp[idx].sv);
    }
    Inliers in;
    for (int round = 0; round < 2; ++round) {
      in.pixels.clear();
      in.points.clear();
      for (size_t j = 0; j < px.pixel.size(); ++j) {
        const int su = px.sub[j] % SW_, sv = px.sub[j] / SW_;
        if (su < u0 || su > u1 || sv < v0 || sv > v1) continue;
        // A cylinder found earlier in this component took it.
        if (label_[px.pixel[j]] >= n_planes_) continue;
        if (!on_side(cp, m, px.p[j], px.band[j], px.sub[j])) continue;
        in.pixels.push_back(px.pixel[j]);
        in.points.push_back(px.p[j]);
      }
      if (static_cast<int>(in.points.size()) < P_.min_cylinder_points) break;
      refine(strided(in.points, kMaxRefinePoints), m);
    }
    return in;
  }

  // A pixel of the component (point p, inlier band band_m, sub-grid cell sub) lies on the side of
  // cylinder m.
  bool on_side(const std::vector<Point>& cp, const Model& m, const Eigen::Vector3d& p,
               double band_m, int sub) const {
    if (std::abs(m.residual(p)) > band_m) return false;
    // Where normals are trustworthy, a cap or the surface the cylinder stands on is not its side.
    const int mi = member_of_[sub];
    return !(mi >= 0 && cp[mi].normal_ok && cp[mi].sigma < kNormalGateRadii * m.r &&
             std::abs(cp[mi].n.dot(m.a)) > 0.5);
  }

  // The structural checks on the geometric fit first (cheap), the fit along the rays only for what
  // passes them, then the checks again; an accepted cylinder is appended and labels its inliers.
  bool accept(Model& m, const Inliers& in) {
    Primitive prim;
    InlierVerdicts once;  // what depends on the inliers alone, for both evaluations
    bool ok = evaluate(m, in, prim, once);
    if (ok) fit_along_rays(in, m);
    if (ok) ok = evaluate(m, in, prim, once);
    if (!ok) return false;
    const int id = static_cast<int>(prims_.size());
    for (size_t i : in.pixels) label_[i] = id;
    prims_.push_back(std::move(prim));
    accepted_.push_back({m, in});
    ++found_;
    return true;
  }

  // Most of cylinder a's inliers lie inside cylinder b's solid, grown by the noise and by grow_m.
  bool inside(const Found& a, const Primitive& b, double grow_m) const {
    const auto pts = strided(a.in.points, kMaxPartTestPoints);
    int inside = 0;
    for (const auto& p : pts) {
      const Eigen::Vector3d v = p - b.axis_point_S;
      const double t = v.dot(b.axis_S);
      const double radial = (v - t * b.axis_S).norm();
      const double grow = grow_m + kPartBandSigmas * P_.sigma((p - vp_).norm());
      inside += radial <= b.radius_m + grow && std::abs(t) <= 0.5 * b.length_m + b.radius_m;
    }
    return static_cast<double>(inside) >= kPartShare * static_cast<double>(pts.size());
  }

  // Cylinder a's pixels touch label b's with no jump in depth (the jump of the components' growth).
  bool attached(const Found& a, int b) const {
    int touching = 0;
    for (size_t i : a.in.pixels) {
      const int u = static_cast<int>(i % W_), v = static_cast<int>(i / W_);
      const float jump = 3.0f * static_cast<float>(P_.sigma(range_[i])) + 0.03f * range_[i];
      const int off[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& o : off) {
        const int nu = u + o[0], nv = v + o[1];
        if (nu < 0 || nv < 0 || nu >= W_ || nv >= H_) continue;
        const size_t ni = static_cast<size_t>(nv) * W_ + nu;
        touching += label_[ni] == b && std::abs(range_[ni] - range_[i]) <= jump;
      }
      if (touching >= kMinTouchingPixels) return true;
    }
    return false;
  }

  // Cylinder i is a part of cylinder j's object (both indices into accepted_).
  bool part_of(int i, int j, int first) const {
    const Found& a = accepted_[i];
    const Primitive& b = prims_[first + j];
    return inside(a, b, 0.0) || (inside(a, b, 2.0 * a.m.r) && attached(a, first + j));
  }

  // One object, one cylinder. A sensor sees one object as several cylinders: a mug's flattened
  // front, its inside over the rim, its handle. A cylinder inside another's solid is a part of the
  // same object; each group of parts keeps the model that fits all of the object's points best.
  // The object's pixels all take its label; the primitive is described on those the model fits.
  void merge_parts() {
    const int n = static_cast<int>(accepted_.size()), first = static_cast<int>(prims_.size()) - n;
    std::vector<int> root(n);
    std::iota(root.begin(), root.end(), 0);
    const auto find = [&](int i) {
      while (root[i] != i) i = root[i] = root[root[i]];
      return i;
    };
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (part_of(i, j, first) || part_of(j, i, first)) root[find(i)] = find(j);
      }
    }
    std::vector<Primitive> kept;
    for (int g = 0; g < n; ++g) {
      if (find(g) != g) continue;
      Inliers object;
      std::vector<int> members;
      for (int i = 0; i < n; ++i) {
        if (find(i) != g) continue;
        members.push_back(i);
        object = united(object, accepted_[i].in);
      }
      const int id = first + static_cast<int>(kept.size());
      kept.push_back(object_cylinder(members, object, first));
      for (size_t px : object.pixels) label_[px] = id;
    }
    prims_.resize(first);
    prims_.insert(prims_.end(), std::make_move_iterator(kept.begin()),
                  std::make_move_iterator(kept.end()));
  }

  // The primitive of one object seen as `members`: the member's model whose silhouette matches the
  // object's (see silhouette_error), described on the object's points within its inlier band.
  Primitive object_cylinder(const std::vector<int>& members, const Inliers& object, int first) {
    if (members.size() == 1) return std::move(prims_[first + members[0]]);
    int best = members[0];
    double best_err = std::numeric_limits<double>::infinity();
    for (int i : members) {
      const double err = silhouette_error(accepted_[i].m, object);
      if (err < best_err) best_err = err, best = i;
    }
    Model m = accepted_[best].m;
    Inliers fitted;
    for (size_t j = 0; j < object.points.size(); ++j) {
      const double band_m = std::max(P_.inlier_sigmas * P_.sigma(range_[object.pixels[j]]), 0.003);
      if (std::abs(m.residual(object.points[j])) > band_m) continue;
      fitted.pixels.push_back(object.pixels[j]);
      fitted.points.push_back(object.points[j]);
    }
    Primitive prim = std::move(prims_[first + best]);
    if (static_cast<int>(fitted.points.size()) >= P_.min_cylinder_points) describe(m, fitted, prim);
    return prim;
  }

  // Seen from the side, a cylinder's outline lies r either side of its axis, across the line of
  // sight; its surface's curvature is what a stereo sensor flattens (a mug's front fits r 79 mm,
  // its outline r 46 mm). The error: how far the object's nearer outline (2nd or 98th percentile
  // across; the other side may carry a handle) lies from r.
  double silhouette_error(const Model& m, const Inliers& object) const {
    const Eigen::Vector3d view = (vp_ - m.c).normalized();
    const Eigen::Vector3d across = m.a.cross(view).normalized();
    std::vector<double> t;
    for (const auto& p : strided(object.points, kMaxPartTestPoints))
      t.push_back((p - m.c).dot(across));
    const double left = -percentile(t, 2), right = percentile(t, 98);
    return std::abs(std::min(left, right) - m.r);
  }

  void fit_along_rays(const Inliers& in, Model& m) const {
    std::vector<double> sig(in.points.size());
    for (size_t j = 0; j < in.points.size(); ++j) sig[j] = P_.sigma(range_[in.pixels[j]]);
    const auto qs = strided(in.points, kMaxRayRefinePoints);
    const auto ss = strided(sig, kMaxRayRefinePoints);
    const double rms_free = refine_along_rays(qs, ss, vp_, m);
    // Nearly vertical (a can, a post): keep the axis along gravity when that fits as well; a
    // short cylinder's tilt is poorly observable and standing objects are vertical.
    if (std::abs(m.a.dot(up_)) > std::cos(kSnapVerticalDeg * kDeg)) {
      Model snapped = m;
      snapped.a = up_;
      if (refine_along_rays(qs, ss, vp_, snapped, /*fixed_axis=*/true) <= kSnapRmsRatio * rms_free)
        m = snapped;
    }
  }

  // Acceptance of a model for the inliers (recentres m on them and fills prim).
  // The checks run cheapest first and stop at the first that fails; those that depend on the
  // inliers alone are kept in `once`.
  bool evaluate(Model& m, const Inliers& in, Primitive& prim, InlierVerdicts& once) const {
    const auto& q = in.points;
    if (!(static_cast<int>(q.size()) >= P_.min_cylinder_points && m.r >= P_.min_radius_m &&
          m.r <= P_.max_radius_m && m.a.allFinite()))
      return false;
    describe(m, in, prim);
    double rsum = 0;
    for (size_t j : in.pixels) rsum += range_[j];
    const double mean_range = rsum / static_cast<double>(q.size());
    const bool thin = m.r < kThinRadiusSigmas * P_.sigma(mean_range);
    if (!(prim.length_m >= std::max(P_.min_cylinder_length_m, m.r) &&
          (!thin || prim.length_m >= kMinThinLengthM) && prim.arc_deg >= P_.min_arc_deg &&
          prim.rms_m <= 2.0 * P_.sigma(mean_range) + 0.002 && !end_on(m, vp_)))
      return false;
    const PlaneVerdict planes = against_planes(m, in);
    if (!planes.beats_planes) return false;
    if (!once.on_plane_unexplained) once.on_plane_unexplained = plane_counts(in, prim);
    if (explained_by_planes(*once.on_plane_unexplained, in.points.size(), planes.took_plane) ||
        flat(m, in, prim, mean_range) || fold(m, in, prim, mean_range))
      return false;
    if (!once.through_gap) once.through_gap = seen_through_gap(in);
    return !*once.through_gap;
  }

  // Of the inliers: those on a plane that was found, and those no plane took (not a tentative
  // plane's).
  std::pair<int, int> plane_counts(const Inliers& in, const Primitive& prim) const {
    const auto& q = in.points;
    double radius_sq = 0;  // of the inliers around their centroid
    for (const auto& p : q) radius_sq = std::max(radius_sq, (p - prim.centroid_S).squaredNorm());
    const std::vector<int> near = planes_near(prim.centroid_S, std::sqrt(radius_sq));
    int on_plane = 0, unexplained = 0;
    for (size_t j = 0; j < q.size(); ++j) {
      if (label_[in.pixels[j]] >= 0) continue;  // a tentative plane's point
      ++unexplained;
      on_plane += on_found_plane(q[j], P_.sigma((q[j] - vp_).norm()), near) ? 1 : 0;
    }
    return {on_plane, unexplained};
  }

  // Most of the inliers lie on planes that were found (a step's edge), or too few are unexplained
  // by any plane (unless the cylinder takes a tentative plane it fits better).
  static bool explained_by_planes(std::pair<int, int> counts, size_t n, bool took_plane) {
    const auto [on_plane, unexplained] = counts;
    return on_plane > static_cast<int>(n) / 2 ||
           (!took_plane &&
            unexplained - on_plane < static_cast<int>(kMinUnexplained * static_cast<double>(n)));
  }

  // The primitive of model m on its inliers: m's axis point moved to the inliers' centroid, the
  // axis oriented (horizontal: pointing right as seen from the sensor; else up), the local frame
  // with x towards the sensor, the length between the 2nd and 98th percentile along the axis, the
  // arc covered, the RMS.
  void describe(Model& m, const Inliers& in, Primitive& prim) const {
    const auto& q = in.points;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : q) centroid += p;
    centroid /= static_cast<double>(q.size());
    m.c += (centroid - m.c).dot(m.a) * m.a;  // the axis point nearest the inliers' centroid
    Eigen::Vector3d a = m.a;
    const Eigen::Vector3d view = (vp_ - m.c).normalized();
    if (std::abs(a.dot(up_)) < std::sin(P_.orientation_tolerance_deg * kDeg)) {
      if (a.dot(up_.cross(view)) < 0) a = -a;
    } else if (a.dot(up_) < 0) {
      a = -a;
    }
    Eigen::Vector3d x = view - view.dot(a) * a;
    x = x.norm() > 1e-9 ? x.normalized() : a.unitOrthogonal();
    const Eigen::Vector3d y = a.cross(x);
    std::vector<double> ts;
    ts.reserve(q.size());
    double sq = 0;
    int bins[kArcBins] = {0};
    for (const auto& p : q) {
      const Eigen::Vector3d v = p - m.c;
      ts.push_back(v.dot(a));
      const double e = m.residual(p);
      sq += e * e;
      ++bins[arc_bin(v.dot(x), v.dot(y))];
    }
    const double t_lo = percentile(ts, 2), t_hi = percentile(ts, 98);
    const int bin_min = std::max(2, static_cast<int>(q.size()) / 200);
    int covered = 0;
    for (int b : bins) covered += b >= bin_min ? 1 : 0;
    prim.type = PrimitiveType::cylinder;
    prim.radius_m = m.r;
    prim.length_m = t_hi - t_lo;
    prim.arc_deg = covered * 360.0 / kArcBins;
    prim.axis_S = a;
    prim.axis_point_S = m.c + a * (0.5 * (t_lo + t_hi));
    prim.X_SP.linear() << x, y, a;
    prim.X_SP.translation() = prim.axis_point_S;
    prim.extent_m = Eigen::Vector2d(2 * m.r, 2 * m.r);
    prim.area_m2 = 2 * std::numbers::pi * m.r * prim.length_m;
    prim.centroid_S = centroid;
    prim.inliers = static_cast<int>(q.size());
    prim.rms_m = std::sqrt(sq / static_cast<double>(q.size()));
    prim.gravity = classify_axis(a, up_, P_.orientation_tolerance_deg, &prim.angle_to_up_deg);
  }

  // Points on a plane that was found (a step edge, a box corner) are no cylinder. Where the
  // cylinder takes most of a tentative plane, it must also fit that plane's points better than the
  // plane does.
  PlaneVerdict against_planes(const Model& m, const Inliers& in) const {
    std::vector<double> cyl_sq(n_planes_, 0.0), plane_sq(n_planes_, 0.0);
    std::vector<int> overlap(n_planes_, 0);
    for (size_t j = 0; j < in.points.size(); ++j) {
      const int l = label_[in.pixels[j]];
      if (l < 0 || l >= n_planes_) continue;
      const double e = m.residual(in.points[j]);
      const double d = prims_[l].normal_S.dot(in.points[j]) + prims_[l].offset_m;
      cyl_sq[l] += e * e;
      plane_sq[l] += d * d;
      ++overlap[l];
    }
    PlaneVerdict v;
    for (int pi = 0; pi < n_planes_; ++pi) {
      // A long narrow strip (a post, a leg, a rail seen as flat within the noise) goes to a
      // cylinder that fits about as well; wider planes need a clearly better fit.
      const Primitive& pl = prims_[pi];
      const bool strip =
          pl.extent_m.x() >= kStripElongation * pl.extent_m.y() && pl.extent_m.y() <= kStripWidthM;
      const double ratio = strip ? kStripFit : kBetterFit;
      if (2 * overlap[pi] < pl.inliers) continue;
      if (cyl_sq[pi] >= ratio * ratio * plane_sq[pi])
        v.beats_planes = false;
      else
        v.took_plane = true;
    }
    return v;
  }

  // Seen through a gap (a strip of wall or floor between two nearer surfaces) rather than in front
  // of a background: the pixels beside the inliers are mostly nearer.
  bool seen_through_gap(const Inliers& in) const {
    const auto& inl = in.pixels;
    const uint32_t mark = ++epoch_;  // in_set_[i] == mark: pixel i is an inlier
    if (in_set_.empty()) in_set_.assign(static_cast<size_t>(W_) * H_, 0);
    for (size_t i : inl) in_set_[i] = mark;
    const auto in_set = [&](size_t i) { return in_set_[i] == mark; };
    int beside = 0, beside_nearer = 0;
    for (size_t j = 0; j < inl.size(); j += 3) {
      const int u = static_cast<int>(inl[j] % W_), v = static_cast<int>(inl[j] / W_);
      const int off[4][2] = {{kBesidePx, 0}, {-kBesidePx, 0}, {0, kBesidePx}, {0, -kBesidePx}};
      for (const auto& o : off) {
        const int nu = u + o[0], nv = v + o[1];
        if (nu < 0 || nv < 0 || nu >= W_ || nv >= H_) continue;
        const size_t ni = static_cast<size_t>(nv) * W_ + nu;
        if (in_set(ni)) continue;
        ++beside;
        if (valid_[ni] && range_[ni] < range_[inl[j]] - 3.0 * P_.sigma(range_[inl[j]]))
          ++beside_nearer;
      }
    }
    return beside > 0 && 2 * beside_nearer > beside;
  }

  // A box's edge fits a cylinder of about its own size within the noise, and so does its corner
  // (two sides and the top). The inliers split by their angle around the axis: a fold when two
  // planes, one each side of some bin boundary, fit them with an RMS below min_fold_rms_ratio times
  // the cylinder's; a corner when three planes fit them with kCornerRmsRatio times that (three
  // planes follow a true cylinder's arc within the noise: only a clearly better fit tells). Thinner
  // cylinders (below kFoldTestSigmas) cannot be told from a fold by their residuals and are kept.
  bool fold(const Model& m, const Inliers& in, const Primitive& prim, double mean_range) const {
    if (m.r < kFoldTestSigmas * P_.sigma(mean_range)) return false;
    Moments bins[kArcBins], total;
    const Eigen::Vector3d x = prim.X_SP.linear().col(0), y = prim.X_SP.linear().col(1);
    for (const auto& p : in.points) {
      const Eigen::Vector3d v = p - prim.axis_point_S;
      bins[arc_bin(v.dot(x), v.dot(y))].add(p - prim.centroid_S);
    }
    for (const auto& b : bins) total.add(b);
    const double limit = P_.min_fold_rms_ratio * prim.rms_m;
    return split_rms(bins, total, 2) < limit || split_rms(bins, total, 3) < kCornerRmsRatio * limit;
  }

  // The RMS of the best split of the arc's bins into `pieces` (2 or 3) runs, one plane each, each
  // with kMinFoldShare of the points at least.
  static double split_rms(const Moments (&bins)[kArcBins], const Moments& total, int pieces) {
    const double min_piece = kMinFoldShare * total.n;
    const auto piece_sq = [&](const Moments& p) {
      const double r = plane_rms(p);
      return p.n * r * r;
    };
    double best_sq = std::numeric_limits<double>::infinity();
    Moments first;
    for (int k1 = 0; k1 + 1 < kArcBins; ++k1) {
      first.add(bins[k1]);
      if (first.n < min_piece) continue;
      const Moments rest = total.minus(first);
      if (pieces == 2) {
        if (rest.n >= min_piece) best_sq = std::min(best_sq, piece_sq(first) + piece_sq(rest));
        continue;
      }
      Moments second;
      for (int k2 = k1 + 1; k2 + 1 < kArcBins; ++k2) {
        second.add(bins[k2]);
        const Moments third = rest.minus(second);
        if (second.n < min_piece || third.n < min_piece) continue;
        best_sq = std::min(best_sq, piece_sq(first) + piece_sq(second) + piece_sq(third));
      }
    }
    return std::sqrt(best_sq / total.n);
  }

  // A plane that fits as well makes a wide, flat "cylinder" a plane; only thin cylinders (radius
  // within a few noise sigmas) cannot be told apart by their residuals and are kept by shape.
  bool flat(const Model& m, const Inliers& in, const Primitive& prim, double mean_range) const {
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& p : in.points)
      C.noalias() += (p - prim.centroid_S) * (p - prim.centroid_S).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pes;
    pes.computeDirect(C / static_cast<double>(in.points.size()));
    const double plane_rms = std::sqrt(std::max(0.0, pes.eigenvalues()[0]));
    return m.r >= kFlatTestSigmas * P_.sigma(mean_range) && plane_rms <= kFlatRatio * prim.rms_m;
  }

  const Cloud& cloud_;
  const Eigen::Vector3d& up_;
  const std::vector<uint8_t>& valid_;
  const std::vector<float>& range_;
  std::vector<int32_t>& label_;
  std::vector<Primitive>& prims_;
  const std::vector<bool>& tentative_;
  const SegmentationParams& P_;
  std::vector<int32_t>& comp_;
  std::vector<int32_t>& queue_;
  const int W_, H_, s_, SW_, SH_;
  const Eigen::Vector3d vp_;
  const int n_planes_;
  const int min_sub_;
  SplitMix64 rng_;
  std::vector<int> member_of_;
  std::vector<Eigen::Vector3d> nb_;  // neighbourhood of a hypothesis (reused)
  std::vector<Found> accepted_;      // per cylinder found: its model and inliers
  // Per pixel: the epoch that last marked it as an inlier (seen_through_gap's set, O(1) lookups).
  mutable std::vector<uint32_t> in_set_;
  mutable uint32_t epoch_ = 0;
  int found_ = 0;
};

}  // namespace

void find_cylinders(const Cloud& cloud, const Eigen::Vector3d& up,
                    const std::vector<uint8_t>& valid, const std::vector<float>& range,
                    std::vector<int32_t>& label, std::vector<Primitive>& prims,
                    const std::vector<bool>& tentative, const SegmentationParams& P,
                    std::vector<int32_t>& comp, std::vector<int32_t>& queue) {
  CylinderSearch(cloud, up, valid, range, label, prims, tentative, P, comp, queue).run();
}

}  // namespace afford::perception
