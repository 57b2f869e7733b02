#include <afford/robot/collision.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace afford::robot {
namespace {

// Support point of a shape in direction d (world): the point of the shape farthest along d.
Eigen::Vector3d support(const PlacedShape& s, const Eigen::Vector3d& d) {
  const Eigen::Vector3d dl = s.R.transpose() * d;  // direction in the shape frame
  Eigen::Vector3d local;
  switch (s.kind) {
    case CollisionShape::Kind::box:
      local = {std::copysign(s.size.x() / 2, dl.x()), std::copysign(s.size.y() / 2, dl.y()),
               std::copysign(s.size.z() / 2, dl.z())};
      break;
    case CollisionShape::Kind::sphere: {
      const double n = dl.norm();
      local = n > 0 ? Eigen::Vector3d(dl * (s.size.x() / n)) : Eigen::Vector3d::Zero();
      break;
    }
    default: {  // capsule (and cylinder, checked as its capsule): segment along z plus radius
      const double n = dl.norm();
      local = Eigen::Vector3d(0, 0, std::copysign(s.size.y() / 2, dl.z()));
      if (n > 0) local += dl * (s.size.x() / n);
      break;
    }
  }
  return s.R * local + s.p;
}

Eigen::Vector3d minkowski(const PlacedShape& a, const PlacedShape& b, const Eigen::Vector3d& d,
                          double margin) {
  const Eigen::Vector3d m = support(a, d) - support(b, -d);
  const double n = d.norm();
  return margin > 0 && n > 0 ? Eigen::Vector3d(m + d * (margin / n)) : m;
}

bool same_direction(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.dot(b) > 0;
}

// The simplex update of GJK's boolean version: keeps the sub-simplex closest to the origin and
// returns the next search direction; true when the tetrahedron contains the origin.
bool do_simplex(std::vector<Eigen::Vector3d>& s, Eigen::Vector3d& d) {
  const Eigen::Vector3d a = s.back();
  const Eigen::Vector3d ao = -a;
  if (s.size() == 2) {
    const Eigen::Vector3d b = s[0];
    const Eigen::Vector3d ab = b - a;
    if (same_direction(ab, ao)) {
      d = ab.cross(ao).cross(ab);
      if (d.squaredNorm() < 1e-30) return true;  // the origin is on the segment
    } else {
      s = {a};
      d = ao;
    }
    return false;
  }
  if (s.size() == 3) {
    const Eigen::Vector3d b = s[1], c = s[0];
    const Eigen::Vector3d ab = b - a, ac = c - a, abc = ab.cross(ac);
    if (same_direction(abc.cross(ac), ao)) {
      if (same_direction(ac, ao)) {
        s = {c, a};
        d = ac.cross(ao).cross(ac);
      } else {
        s = {b, a};
        return do_simplex(s, d);
      }
    } else if (same_direction(ab.cross(abc), ao)) {
      s = {b, a};
      return do_simplex(s, d);
    } else if (same_direction(abc, ao)) {
      d = abc;
    } else {
      s = {b, c, a};
      d = -abc;
    }
    if (d.squaredNorm() < 1e-30) return true;  // the origin is on the triangle
    return false;
  }
  // Tetrahedron a (newest), b, c, d.
  const Eigen::Vector3d b = s[2], c = s[1], dd = s[0];
  const Eigen::Vector3d ab = b - a, ac = c - a, ad = dd - a;
  const Eigen::Vector3d abc = ab.cross(ac), acd = ac.cross(ad), adb = ad.cross(ab);
  if (same_direction(abc, ao)) {
    s = {c, b, a};
    return do_simplex(s, d);
  }
  if (same_direction(acd, ao)) {
    s = {dd, c, a};
    return do_simplex(s, d);
  }
  if (same_direction(adb, ao)) {
    s = {b, dd, a};
    return do_simplex(s, d);
  }
  return true;
}

double bounding_radius(CollisionShape::Kind kind, const Eigen::Vector3d& size) {
  switch (kind) {
    case CollisionShape::Kind::box:
      return 0.5 * size.norm();
    case CollisionShape::Kind::sphere:
      return size.x();
    default:
      return size.x() + 0.5 * size.y();
  }
}

}  // namespace

double bounding_radius(const PlacedShape& s) {
  return bounding_radius(s.kind, s.size);
}

double distance(const PlacedShape& a, const PlacedShape& b, double tolerance_m) {
  if (intersect(a, b)) return 0.0;
  // The centres lie inside the shapes: they come within the centres' distance.
  double lo = 0.0, hi = (a.p - b.p).norm() + tolerance_m;
  while (hi - lo > tolerance_m) {
    const double mid = 0.5 * (lo + hi);
    (intersect(a, b, mid) ? hi : lo) = mid;
  }
  return hi;
}

bool intersect(const PlacedShape& a, const PlacedShape& b, double margin) {
  Eigen::Vector3d d = b.p - a.p;
  if (d.squaredNorm() < 1e-30) d = Eigen::Vector3d::UnitX();
  std::vector<Eigen::Vector3d> s;
  s.reserve(4);
  s.push_back(minkowski(a, b, d, margin));
  d = -s.back();
  // Convex shapes: GJK converges in a handful of iterations; the bound only guards degenerate
  // input.
  for (int iter = 0; iter < 64; ++iter) {
    if (d.squaredNorm() < 1e-30) return true;
    const Eigen::Vector3d p = minkowski(a, b, d, margin);
    if (p.dot(d) < 0) return false;  // a separating direction
    s.push_back(p);
    if (do_simplex(s, d)) return true;
  }
  return true;  // not separated: report a collision (the safe answer)
}

PlacedShape place(const CollisionShape& c, const Eigen::Isometry3d& X_WL) {
  const Eigen::Isometry3d X = X_WL * c.X_LS;
  return PlacedShape{c.kind, X.linear(), X.translation(), c.size};
}

std::vector<LinkShape> link_shapes(const RobotModel& model, const RobotData& data) {
  std::vector<LinkShape> out;
  const auto& links = model.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].collision.empty()) continue;
    const Eigen::Isometry3d X_WL = frame_pose(model, data, static_cast<int>(i));
    for (const auto& c : links[i].collision) out.push_back({static_cast<int>(i), place(c, X_WL)});
  }
  return out;
}

double penetration_depth(const PlacedShape& a, const PlacedShape& b, double tolerance_m) {
  if (!intersect(a, b)) return 0.0;
  // The deepest a point can lie inside b: its smallest half size or its radius.
  const double deepest = b.kind == CollisionShape::Kind::box ? 0.5 * b.size.minCoeff() : b.size.x();
  const auto shrunk = [&](double d) {
    PlacedShape s = b;
    if (s.kind == CollisionShape::Kind::box)
      s.size -= Eigen::Vector3d::Constant(2 * d);
    else
      s.size.x() -= d;  // a sphere's or capsule's radius; a capsule's segment stays
    return s;
  };
  double lo = 0.0, hi = deepest;  // a meets b shrunk by lo, and not (or only just) by hi
  if (intersect(a, shrunk(hi))) return hi;
  while (hi - lo > tolerance_m) {
    const double mid = 0.5 * (lo + hi);
    (intersect(a, shrunk(mid)) ? lo : hi) = mid;
  }
  return lo;
}

SelfCollision::SelfCollision(const RobotModel& model, const RobotDescription& description) {
  const auto& links = model.links();
  shapes_of_link_.assign(links.size(), {});
  for (std::size_t i = 0; i < links.size(); ++i) {
    for (const auto& c : links[i].collision) {
      shapes_of_link_[i].push_back(static_cast<int>(shapes_.size()));
      shapes_.push_back(
          Shape{static_cast<int>(i), c, c.X_LS.translation(), bounding_radius(c.kind, c.size)});
    }
  }
  // The nearest ancestor with shapes: links without shapes are transparent for adjacency.
  const auto shaped_parent = [&](int l) {
    for (int p = links[static_cast<std::size_t>(l)].parent; p >= 0;
         p = links[static_cast<std::size_t>(p)].parent) {
      if (!shapes_of_link_[static_cast<std::size_t>(p)].empty()) return p;
    }
    return -1;
  };
  std::set<std::pair<int, int>> skip;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (shapes_of_link_[i].empty()) continue;
    const int p = shaped_parent(static_cast<int>(i));
    if (p >= 0) skip.insert(std::minmax(p, static_cast<int>(i)));
  }
  for (const auto& [a, b] : description.allowed_collision_pairs) skip.insert(std::minmax(a, b));
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (shapes_of_link_[i].empty()) continue;
    for (std::size_t j = i + 1; j < links.size(); ++j) {
      if (shapes_of_link_[j].empty()) continue;
      if (!skip.count({static_cast<int>(i), static_cast<int>(j)}))
        pairs_.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
}

bool SelfCollision::in_collision(const RobotModel& model, const RobotData& data,
                                 std::pair<int, int>* first) const {
  // World poses of the links with shapes, once.
  thread_local std::vector<Eigen::Isometry3d> X;
  X.resize(shapes_of_link_.size());
  for (std::size_t i = 0; i < shapes_of_link_.size(); ++i) {
    if (!shapes_of_link_[i].empty()) X[i] = frame_pose(model, data, static_cast<int>(i));
  }
  for (const auto& [la, lb] : pairs_) {
    for (int ia : shapes_of_link_[static_cast<std::size_t>(la)]) {
      const Shape& sa = shapes_[static_cast<std::size_t>(ia)];
      const Eigen::Vector3d ca = X[static_cast<std::size_t>(la)] * sa.center_L;
      for (int ib : shapes_of_link_[static_cast<std::size_t>(lb)]) {
        const Shape& sb = shapes_[static_cast<std::size_t>(ib)];
        const Eigen::Vector3d cb = X[static_cast<std::size_t>(lb)] * sb.center_L;
        const double r = sa.radius + sb.radius;
        if ((ca - cb).squaredNorm() > r * r) continue;
        if (intersect(place(sa.shape, X[static_cast<std::size_t>(la)]),
                      place(sb.shape, X[static_cast<std::size_t>(lb)]))) {
          if (first) *first = {la, lb};
          return true;
        }
      }
    }
  }
  return false;
}

std::vector<int> limb_of(const RobotModel& model, int link) {
  const auto& links = model.links();
  std::vector<int> children(links.size(), 0);
  for (const auto& l : links)
    if (l.parent >= 0) ++children[static_cast<std::size_t>(l.parent)];
  int top = link;
  while (links[static_cast<std::size_t>(top)].parent >= 0 &&
         children[static_cast<std::size_t>(links[static_cast<std::size_t>(top)].parent)] == 1)
    top = links[static_cast<std::size_t>(top)].parent;
  // top and everything below it (links are in topological order: parents first).
  std::vector<int> out = {top};
  for (std::size_t i = static_cast<std::size_t>(top) + 1; i < links.size(); ++i) {
    if (std::find(out.begin(), out.end(), links[i].parent) != out.end())
      out.push_back(static_cast<int>(i));
  }
  return out;
}

double SelfCollision::limb_distance(const RobotModel& model, const RobotData& data,
                                    const std::vector<int>& limb, double cutoff_m) const {
  const auto in_limb = [&](int l) { return std::find(limb.begin(), limb.end(), l) != limb.end(); };
  double best = cutoff_m;
  for (const auto& [la, lb] : pairs_) {
    if (in_limb(la) == in_limb(lb)) continue;
    const Eigen::Isometry3d XA = frame_pose(model, data, la), XB = frame_pose(model, data, lb);
    for (int ia : shapes_of_link_[static_cast<std::size_t>(la)]) {
      const Shape& sa = shapes_[static_cast<std::size_t>(ia)];
      for (int ib : shapes_of_link_[static_cast<std::size_t>(lb)]) {
        const Shape& sb = shapes_[static_cast<std::size_t>(ib)];
        if ((XA * sa.center_L - XB * sb.center_L).norm() - sa.radius - sb.radius >= best) continue;
        best = std::min(best, distance(place(sa.shape, XA), place(sb.shape, XB)));
      }
    }
  }
  return best;
}

}  // namespace afford::robot
