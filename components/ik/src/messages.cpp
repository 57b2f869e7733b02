#include <afford/ik/messages.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <afford/affordances/messages.hpp>
#include <afford/msg/eigen_conversions.hpp>

namespace afford::ik {

namespace {

// The most solver starts a request may ask for (each one up to the time budget's share).
constexpr uint32_t kMaxSeeds = 200;

const char* shape_name(robot::CollisionShape::Kind k) {
  switch (k) {
    case robot::CollisionShape::Kind::box:
      return "box";
    case robot::CollisionShape::Kind::sphere:
      return "sphere";
    default:
      return "capsule";  // cylinders are checked as their capsules
  }
}

}  // namespace

msg::IkObstacle to_msg(const Obstacle& o) {
  msg::IkObstacle m;
  m.name(o.name);
  m.primitive(o.primitive);
  m.shape(shape_name(o.shape.kind));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = o.shape.R;
  X.translation() = o.shape.p;
  m.pose(msg::to_msg(X));
  m.size(msg::to_msg(o.shape.size));
  return m;
}

Obstacle from_msg(const msg::IkObstacle& m) {
  Obstacle o;
  o.name = m.name();
  o.primitive = m.primitive() < 0 ? -1 : m.primitive();
  const std::string& s = m.shape();
  using Kind = robot::CollisionShape::Kind;
  if (s != "box" && s != "capsule" && s != "sphere")
    throw std::invalid_argument(
        fmt::format("obstacle '{}': shape '{}' is none of box, capsule, sphere", o.name, s));
  o.shape.kind = s == "box" ? Kind::box : s == "sphere" ? Kind::sphere : Kind::capsule;
  const Eigen::Isometry3d X = msg::from_msg(m.pose());  // throws on a non-finite pose
  o.shape.R = X.linear();
  o.shape.p = X.translation();
  o.shape.size = msg::from_msg(m.size());
  const int used = o.shape.kind == Kind::box ? 3 : o.shape.kind == Kind::capsule ? 2 : 1;
  for (int i = 0; i < used; ++i) {
    if (!(o.shape.size[i] >= 0) || !std::isfinite(o.shape.size[i]))
      throw std::invalid_argument(
          fmt::format("obstacle '{}': size must be finite and >= 0 (m), got {} {} {}", o.name,
                      o.shape.size.x(), o.shape.size.y(), o.shape.size.z()));
  }
  return o;
}

msg::IkRequest to_msg(const Request& r) {
  msg::IkRequest m;
  for (const auto& t : r.targets) {
    msg::IkTarget x;
    x.end_effector(t.end_effector);
    x.name(t.name);
    x.tsr(affordances::to_msg(t.tsr));
    for (const auto& h : t.pose_hints) x.pose_hints().push_back(msg::to_msg(h));
    for (const auto& q : t.outline_W) {
      msg::Point2 p;
      p.x(q.x());
      p.y(q.y());
      x.outline().push_back(p);
    }
    x.primitive(t.primitive);
    m.targets().push_back(std::move(x));
  }
  for (const auto& o : r.obstacles) m.obstacles().push_back(to_msg(o));
  m.collision_tolerance_m(r.collision_tolerance_m);
  m.contact_tolerance_m(r.contact_tolerance_m);
  m.contact_margin_m(r.contact_margin_m);
  m.check_path(r.check_path);
  m.path_step_rad(r.path_step_rad);
  m.stability_margin_m(r.stability_margin_m);
  m.time_budget_s(r.time_budget_s);
  m.max_seeds(static_cast<uint32_t>(std::max(0, r.max_seeds)));
  for (const auto& s : r.extra_seeds) m.seeds().emplace_back(s.data(), s.data() + s.size());
  m.initial(std::vector<double>(r.initial.data(), r.initial.data() + r.initial.size()));
  return m;
}

Request from_msg(const msg::IkRequest& m, int dof) {
  Request r;
  for (const auto& t : m.targets()) {
    Target x;
    x.end_effector = t.end_effector();
    x.name = t.name().empty() ? t.end_effector() : t.name();
    x.tsr = affordances::from_msg(t.tsr());
    for (const auto& h : t.pose_hints()) x.pose_hints.push_back(msg::from_msg(h));
    for (const auto& q : t.outline()) {
      if (!std::isfinite(q.x()) || !std::isfinite(q.y()))
        throw std::invalid_argument(
            fmt::format("target '{}': an outline point is not finite", x.name));
      x.outline_W.emplace_back(q.x(), q.y());
    }
    x.primitive = t.primitive() < 0 ? -1 : t.primitive();
    r.targets.push_back(std::move(x));
  }
  for (const auto& o : m.obstacles()) r.obstacles.push_back(from_msg(o));
  if (m.collision_tolerance_m() > 0) r.collision_tolerance_m = m.collision_tolerance_m();
  if (m.contact_tolerance_m() > 0) r.contact_tolerance_m = m.contact_tolerance_m();
  if (m.contact_margin_m() > 0) r.contact_margin_m = m.contact_margin_m();
  r.check_path = m.check_path();
  if (m.path_step_rad() > 0) r.path_step_rad = m.path_step_rad();
  if (m.stability_margin_m() > 0) r.stability_margin_m = m.stability_margin_m();
  if (m.time_budget_s() > 0) r.time_budget_s = m.time_budget_s();
  // Bounded: a request cannot make the service start more than kMaxSeeds solves.
  if (m.max_seeds() > 0)
    r.max_seeds = static_cast<int>(std::min<uint32_t>(m.max_seeds(), kMaxSeeds));
  const auto configuration = [dof](const std::vector<double>& v, const char* what) {
    if (static_cast<int>(v.size()) != dof)
      throw std::invalid_argument(
          fmt::format("{} has {} values, the robot {} joints", what, v.size(), dof));
    return Eigen::Map<const Eigen::VectorXd>(v.data(), dof).eval();
  };
  for (const auto& s : m.seeds()) r.extra_seeds.push_back(configuration(s, "a seed"));
  if (!m.initial().empty()) r.initial = configuration(m.initial(), "the initial configuration");
  return r;
}

}  // namespace afford::ik
