#include <afford/ik/scene.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace afford::ik {
namespace {

robot::PlacedShape plane_box(const perception::Primitive& p, const Eigen::Isometry3d& X_SC) {
  Eigen::Vector2d lo = -0.5 * p.extent_m, hi = 0.5 * p.extent_m;
  if (p.hull_P.size() >= 3) {
    lo = hi = p.hull_P.front();
    for (const auto& v : p.hull_P) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  }
  const Eigen::Vector2d inset =
      Eigen::Vector2d::Constant(kOutlineInsetM).cwiseMin(0.25 * (hi - lo));
  lo += inset;
  hi -= inset;
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  const Eigen::Isometry3d X_SP = X_SC * p.X_SP;
  // P's z is the normal toward the sensor: the box lies behind the surface.
  const Eigen::Vector3d centre_P(c.x(), c.y(), -0.5 * kPlaneObstacleThicknessM);
  return {robot::CollisionShape::Kind::box, X_SP.linear(), X_SP * centre_P,
          Eigen::Vector3d(hi.x() - lo.x(), hi.y() - lo.y(), kPlaneObstacleThicknessM)};
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool is_contact(const SceneRules& rules, int link, int primitive) {
  return std::find(rules.contacts.begin(), rules.contacts.end(), std::make_pair(link, primitive)) !=
         rules.contacts.end();
}

bool is_ignored(const SceneRules& rules, int link, int primitive) {
  return std::find(rules.ignored.begin(), rules.ignored.end(), std::make_pair(link, primitive)) !=
         rules.ignored.end();
}

// A plane obstacle's surface: the box's face towards the sensor (its +z), as plane_box makes it.
struct Surface {
  Eigen::Isometry3d X_SF;  // z: the normal, towards the sensor
  Eigen::Vector2d half;    // the rectangle's half sides (m)
};

Surface surface_of(const robot::PlacedShape& box) {
  Surface f;
  f.X_SF.linear() = box.R;
  f.X_SF.translation() = box.p + box.R.col(2) * (0.5 * box.size.z());
  f.half = 0.5 * box.size.head<2>();
  return f;
}

// Whether a point of a surface's plane lies inside b's rectangle (seen along b's normal).
bool inside(const Surface& b, const Eigen::Vector3d& p_S) {
  const Eigen::Vector3d p_F = b.X_SF.inverse() * p_S;
  return std::abs(p_F.x()) <= b.half.x() && std::abs(p_F.y()) <= b.half.y();
}

// Whether the rectangles overlap: a corner or the centre of either inside the other.
bool overlap(const Surface& a, const Surface& b) {
  for (const auto& [u, w] : {std::pair{a, b}, std::pair{b, a}})
    for (const double sx : {-1.0, 0.0, 1.0})
      for (const double sy : {-1.0, 0.0, 1.0})
        if ((sx == 0) == (sy == 0) &&
            inside(w, u.X_SF * Eigen::Vector3d(sx * u.half.x(), sy * u.half.y(), 0)))
          return true;
  return false;
}

bool is_plane_box(const Obstacle& o) {
  return o.primitive >= 0 && o.shape.kind == robot::CollisionShape::Kind::box;
}

// The bounding spheres' gap: a lower bound on the shapes' distance.
double sphere_gap(const robot::PlacedShape& a, const robot::PlacedShape& b) {
  return (a.p - b.p).norm() - robot::bounding_radius(a) - robot::bounding_radius(b);
}

}  // namespace

std::vector<Obstacle> obstacles_of(const std::vector<perception::Primitive>& primitives,
                                   const Eigen::Isometry3d& X_SC) {
  std::vector<Obstacle> out;
  for (const auto& p : primitives) {
    Obstacle o;
    o.primitive = p.id;
    if (p.type == perception::PrimitiveType::plane) {
      o.name = fmt::format("p{} plane", p.id);
      o.shape = plane_box(p, X_SC);
    } else {
      o.name = fmt::format("p{} cylinder", p.id);
      const Eigen::Isometry3d X_SP = X_SC * p.X_SP;
      o.shape = {robot::CollisionShape::Kind::capsule, X_SP.linear(), X_SP.translation(),
                 Eigen::Vector3d(p.radius_m, p.length_m, 0)};
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<int> second_perceptions(const std::vector<Obstacle>& obstacles, int primitive) {
  const auto own = std::find_if(obstacles.begin(), obstacles.end(), [&](const Obstacle& o) {
    return o.primitive == primitive && is_plane_box(o);
  });
  if (own == obstacles.end()) return {};
  const Surface p = surface_of(own->shape);
  const Eigen::Vector3d n_P = p.X_SF.linear().col(2);
  std::vector<int> out;
  for (const auto& o : obstacles) {
    if (o.primitive == primitive || !is_plane_box(o)) continue;
    const Surface f = surface_of(o.shape);
    const Eigen::Vector3d n_F = f.X_SF.linear().col(2);
    const double apart_m = std::abs(n_F.dot(p.X_SF.translation() - f.X_SF.translation()));
    if (n_F.dot(n_P) >= std::cos(kSameSurfaceDeg * std::numbers::pi / 180) &&
        apart_m <= kSameSurfaceM && overlap(p, f))
      out.push_back(o.primitive);
  }
  return out;
}

ScenePair worst_penetration(const std::vector<robot::LinkShape>& shapes,
                            const std::vector<Obstacle>& obstacles, const SceneRules& rules) {
  ScenePair worst{0.0, -1, -1};
  for (const auto& s : shapes) {
    if (contains(rules.unchecked_links, s.link)) continue;
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const auto& o = obstacles[k];
      if (is_ignored(rules, s.link, o.primitive) || sphere_gap(s.shape, o.shape) > 0 ||
          !robot::intersect(s.shape, o.shape))
        continue;
      const double allowed = is_contact(rules, s.link, o.primitive) ? rules.contact_tolerance_m
                                                                    : rules.collision_tolerance_m;
      const double excess = robot::penetration_depth(s.shape, o.shape) - allowed;
      if (excess > worst.value_m) worst = {excess, s.link, static_cast<int>(k)};
    }
  }
  return worst;
}

ScenePair smallest_clearance(const std::vector<robot::LinkShape>& shapes,
                             const std::vector<Obstacle>& obstacles, const SceneRules& rules) {
  ScenePair best;
  for (const auto& s : shapes) {
    if (contains(rules.unchecked_links, s.link)) continue;
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const auto& o = obstacles[k];
      if (is_contact(rules, s.link, o.primitive) || is_ignored(rules, s.link, o.primitive) ||
          sphere_gap(s.shape, o.shape) >= best.value_m)
        continue;
      const double d = robot::intersect(s.shape, o.shape)
                           ? -robot::penetration_depth(s.shape, o.shape)
                           : robot::distance(s.shape, o.shape);
      if (d < best.value_m) best = {d, s.link, static_cast<int>(k)};
    }
  }
  return best;
}

int shaped_link(const robot::RobotModel& model, int link) {
  while (link >= 0 && model.links()[static_cast<std::size_t>(link)].collision.empty())
    link = model.links()[static_cast<std::size_t>(link)].parent;
  return link;
}

}  // namespace afford::ik
