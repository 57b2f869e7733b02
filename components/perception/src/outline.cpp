#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_point.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "geometry.hpp"

namespace afford::perception {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;

PlanarOutline planar_outline(const std::vector<Eigen::Vector3d>& boundary_S,
                             const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                             const Eigen::Vector3d& major_hint) {
  PlanarOutline out;
  Eigen::Vector3d e1 = (major_hint - major_hint.dot(n) * n);
  if (e1.norm() < 1e-9) e1 = n.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3d e2 = n.cross(e1);
  bg::model::multi_point<BPoint> mp;
  mp.reserve(boundary_S.size());
  for (const auto& p : boundary_S) {
    const Eigen::Vector3d d = p - c;
    mp.emplace_back(d.dot(e1), d.dot(e2));
  }
  bg::model::polygon<BPoint> hull;
  if (mp.size() >= 3) bg::convex_hull(mp, hull);
  std::vector<Eigen::Vector2d> h;
  for (const auto& q : hull.outer()) h.emplace_back(q.x(), q.y());
  if (h.size() > 1 && (h.front() - h.back()).norm() < 1e-12) h.pop_back();  // closed ring
  if (h.size() < 3) {
    out.X_SP.linear() << e1, e2, n;
    out.X_SP.translation() = c;
    return out;
  }
  // Minimum-area enclosing rectangle: one of its sides is collinear with a hull edge.
  double best_area = std::numeric_limits<double>::infinity();
  Eigen::Vector2d best_dir(1, 0), best_lo = Eigen::Vector2d::Zero(),
                                  best_hi = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < h.size(); ++k) {
    Eigen::Vector2d d = h[(k + 1) % h.size()] - h[k];
    if (d.norm() < 1e-12) continue;
    d.normalize();
    const Eigen::Vector2d o(-d.y(), d.x());
    Eigen::Vector2d lo(std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const auto& q : h) {
      const Eigen::Vector2d t(q.dot(d), q.dot(o));
      lo = lo.cwiseMin(t);
      hi = hi.cwiseMax(t);
    }
    const double area = (hi - lo).prod();
    if (area < best_area) {
      best_area = area;
      best_dir = d;
      best_lo = lo;
      best_hi = hi;
    }
  }
  Eigen::Vector2d size = best_hi - best_lo;
  Eigen::Vector2d dir = best_dir;
  Eigen::Vector2d centre2 = 0.5 * (best_lo + best_hi);
  Eigen::Vector2d centre_plane =
      centre2.x() * dir + centre2.y() * Eigen::Vector2d(-dir.y(), dir.x());
  if (size.y() > size.x()) {  // x along the long side
    dir = Eigen::Vector2d(-dir.y(), dir.x());
    std::swap(size.x(), size.y());
  }
  // A deterministic sign for x: along the plane's major axis of variance (e1), not against it.
  if (dir.x() < 0) dir = -dir;
  const Eigen::Vector3d x = dir.x() * e1 + dir.y() * e2;
  const Eigen::Vector3d y = n.cross(x);
  out.X_SP.linear() << x, y, n;
  out.X_SP.translation() = c + centre_plane.x() * e1 + centre_plane.y() * e2;
  out.extent_m = size;
  const Eigen::Vector2d xd = dir, yd(-dir.y(), dir.x());
  double signed_area = 0;
  for (const auto& q : h) {
    const Eigen::Vector2d r = q - centre_plane;
    out.hull_P.emplace_back(r.dot(xd), r.dot(yd));
  }
  for (size_t k = 0; k < out.hull_P.size(); ++k) {
    const auto& a = out.hull_P[k];
    const auto& b = out.hull_P[(k + 1) % out.hull_P.size()];
    signed_area += a.x() * b.y() - b.x() * a.y();
  }
  if (signed_area < 0) std::reverse(out.hull_P.begin(), out.hull_P.end());
  out.area_m2 = std::abs(bg::area(hull));
  return out;
}

}  // namespace afford::perception

namespace afford::perception {

void set_outline(Primitive& plane, PlanarOutline outline) {
  plane.X_SP = outline.X_SP;
  plane.extent_m = outline.extent_m;
  plane.hull_P = std::move(outline.hull_P);
  plane.area_m2 = outline.area_m2;
}

std::vector<Eigen::Vector3d> hull_points(const Primitive& plane) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(plane.hull_P.size());
  for (const auto& h : plane.hull_P) out.push_back(plane.X_SP * Eigen::Vector3d(h.x(), h.y(), 0));
  return out;
}

Primitive expressed_in(const Primitive& p_B, const Eigen::Isometry3d& X_AB) {
  Primitive p = p_B;
  const Eigen::Matrix3d R_AB = X_AB.linear();
  p.X_SP = X_AB * p_B.X_SP;
  p.normal_S = R_AB * p_B.normal_S;
  // n_B . p_B + d = 0 with p_B = R_AB^T (p_A - t): n_A . p_A + d - n_A . t = 0.
  p.offset_m = p_B.offset_m - p.normal_S.dot(X_AB.translation());
  if (p.type == PrimitiveType::cylinder) {  // a plane's axis fields are unused (zero)
    p.axis_point_S = X_AB * p_B.axis_point_S;
    p.axis_S = R_AB * p_B.axis_S;
  }
  p.centroid_S = X_AB * p_B.centroid_S;
  return p;
}

}  // namespace afford::perception
