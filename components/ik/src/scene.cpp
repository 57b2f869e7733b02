#include <afford/ik/scene.hpp>

#include <algorithm>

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

ScenePair worst_penetration(const std::vector<robot::LinkShape>& shapes,
                            const std::vector<Obstacle>& obstacles, const SceneRules& rules) {
  ScenePair worst{0.0, -1, -1};
  for (const auto& s : shapes) {
    if (contains(rules.unchecked_links, s.link)) continue;
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const auto& o = obstacles[k];
      if (sphere_gap(s.shape, o.shape) > 0 || !robot::intersect(s.shape, o.shape)) continue;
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
      if (is_contact(rules, s.link, o.primitive) || sphere_gap(s.shape, o.shape) >= best.value_m)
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
