#include <afford/robot/stability.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include <afford/core/geometry.hpp>

namespace afford::robot {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

SupportPolygon from_vertices(std::vector<Eigen::Vector2d> hull) {
  SupportPolygon s;
  s.vertices = std::move(hull);
  const auto& v = s.vertices;
  if (v.size() < 3) {
    for (const auto& p : v) s.centroid += p / static_cast<double>(v.size());
    return s;
  }
  double a2 = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& p = v[i];
    const auto& q = v[(i + 1) % v.size()];
    const double w = p.x() * q.y() - q.x() * p.y();
    a2 += w;
    c += w * (p + q);
  }
  s.area = 0.5 * a2;
  s.centroid = c / (3.0 * a2);
  s.centroid_depth = signed_distance(s, s.centroid);
  return s;
}

}  // namespace

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

SupportPolygon support_polygon(const std::vector<Eigen::Vector3d>& contacts_W) {
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(contacts_W.size());
  for (const auto& c : contacts_W) xy.emplace_back(c.x(), c.y());
  return from_vertices(convex_hull(std::move(xy)));
}

double signed_distance(const SupportPolygon& s, const Eigen::Vector2d& p) {
  const auto& v = s.vertices;
  if (v.size() < 3) return -std::numeric_limits<double>::infinity();
  double d = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& a = v[i];
    const auto& b = v[(i + 1) % v.size()];
    if (cross(a, b, p) < 0) inside = false;
    d = std::min(d, afford::segment_distance(p, a, b));
  }
  return inside ? d : -d;
}

double stability_index(const SupportPolygon& s, const Eigen::Vector2d& com_xy) {
  if (s.vertices.size() < 3 || s.centroid_depth <= 0) return 0.0;
  const double d = signed_distance(s, com_xy);
  if (d <= 0) return 0.0;
  return std::clamp(d / s.centroid_depth, 0.0, 1.0);
}

SupportPolygon shrink(const SupportPolygon& s, double margin) {
  const auto& v = s.vertices;
  if (v.size() < 3 || margin <= 0) return s;
  // Intersect consecutive inward-offset edges.
  const std::size_t n = v.size();
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a0 = v[(i + n - 1) % n];
    const auto& a1 = v[i];
    const auto& b1 = v[(i + 1) % n];
    const Eigen::Vector2d da = (a1 - a0).normalized(), db = (b1 - a1).normalized();
    const Eigen::Vector2d na(-da.y(), da.x()), nb(-db.y(), db.x());  // inward normals (CCW)
    const Eigen::Vector2d pa = a0 + margin * na, pb = a1 + margin * nb;
    Eigen::Matrix2d A;
    A << da, -db;
    if (std::abs(A.determinant()) < 1e-12) continue;
    const Eigen::Vector2d t = A.fullPivLu().solve(pb - pa);
    out.push_back(pa + t[0] * da);
  }
  // A margin larger than the polygon's inradius leaves nothing: an empty polygon.
  auto hull = convex_hull(out);
  SupportPolygon r = from_vertices(hull);
  if (r.vertices.size() < 3 || r.area <= 0 || s.centroid_depth <= margin) return SupportPolygon{};
  return r;
}

}  // namespace afford::robot
