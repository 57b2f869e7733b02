#include <afford/perception/messages.hpp>

#include <fmt/format.h>

#include <afford/msg/eigen_conversions.hpp>

namespace afford::perception {

Cloud from_msg(const msg::PointCloud& m) {
  const uint64_t n = static_cast<uint64_t>(m.width()) * m.height();
  if (n == 0) throw InputError("empty point cloud (width or height 0)");
  if (m.points().size() != 3 * n) {
    throw InputError(fmt::format("point cloud {} x {} needs {} floats, it has {}", m.width(),
                                 m.height(), 3 * n, m.points().size()));
  }
  Cloud c;
  c.width = m.width();
  c.height = m.height();
  c.frame_id = m.header().frame_id();
  c.points_S.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (uint64_t i = 0; i < n; ++i) {
    c.points_S[i] =
        Eigen::Vector3f(m.points()[3 * i], m.points()[3 * i + 1], m.points()[3 * i + 2]);
    if (!valid(c.points_S[i])) c.points_S[i] = Eigen::Vector3f(nan, nan, nan);
  }
  return c;
}

namespace {

Eigen::Isometry3d iso(const msg::Pose& p) {
  try {
    return msg::from_msg(p);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("primitive: ") + e.what());
  }
}

GravityRelation relation(msg::GravityRelation g) {
  switch (g) {
    case msg::GRAVITY_HORIZONTAL_UP:
      return GravityRelation::horizontal_up;
    case msg::GRAVITY_HORIZONTAL_DOWN:
      return GravityRelation::horizontal_down;
    case msg::GRAVITY_VERTICAL:
      return GravityRelation::vertical;
    default:
      return GravityRelation::inclined;
  }
}

msg::GravityRelation relation(GravityRelation g) {
  switch (g) {
    case GravityRelation::horizontal_up:
      return msg::GRAVITY_HORIZONTAL_UP;
    case GravityRelation::horizontal_down:
      return msg::GRAVITY_HORIZONTAL_DOWN;
    case GravityRelation::vertical:
      return msg::GRAVITY_VERTICAL;
    case GravityRelation::inclined:
      return msg::GRAVITY_INCLINED;
  }
  return msg::GRAVITY_INCLINED;
}

}  // namespace

Primitive from_msg(const msg::Primitive& q) {
  Primitive p;
  p.id = static_cast<int>(q.id());
  p.X_SP = iso(q.pose());
  p.centroid_S = p.X_SP.translation();
  const auto& c = q.coefficients();
  if (q.type() == msg::PRIMITIVE_PLANE) {
    if (c.size() != 4)
      throw InputError(fmt::format("plane #{} has {} coefficients, not 4", q.id(), c.size()));
    p.type = PrimitiveType::plane;
    p.normal_S = Eigen::Vector3d(c[0], c[1], c[2]);
    p.offset_m = c[3];
    p.extent_m = Eigen::Vector2d(q.extent().x(), q.extent().y());
    for (const auto& h : q.hull()) p.hull_P.emplace_back(h.x(), h.y());
  } else {
    if (c.size() != 7)
      throw InputError(fmt::format("cylinder #{} has {} coefficients, not 7", q.id(), c.size()));
    p.type = PrimitiveType::cylinder;
    p.axis_point_S = Eigen::Vector3d(c[0], c[1], c[2]);
    p.axis_S = Eigen::Vector3d(c[3], c[4], c[5]);
    p.radius_m = q.radius();
    p.length_m = q.length();
    p.extent_m = Eigen::Vector2d(2 * p.radius_m, 2 * p.radius_m);
  }
  if (!p.normal_S.allFinite() || !p.axis_S.allFinite())
    throw InputError(fmt::format("primitive #{} is not finite", q.id()));
  p.area_m2 = q.area();
  p.inliers = static_cast<int>(q.inlier_count());
  p.rms_m = q.rms_error();
  p.gravity = relation(q.gravity_relation());
  p.angle_to_up_deg = q.angle_to_up_deg();
  return p;
}

std::vector<Primitive> from_msg(const msg::Primitives& m) {
  std::vector<Primitive> out;
  for (const auto& q : m.primitives()) out.push_back(from_msg(q));
  return out;
}

std::optional<RobotPose> robot_pose_from_msg(const msg::Primitives& m) {
  if (!m.has_robot_pose()) return std::nullopt;
  try {
    return RobotPose{msg::from_msg(m.X_WS()), msg::from_msg(m.X_SC())};
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("primitives' robot pose: ") + e.what());
  }
}

msg::Primitive to_msg(const Primitive& p) {
  msg::Primitive m;
  m.id(static_cast<uint32_t>(p.id));
  m.pose(msg::to_msg(p.X_SP));
  if (p.type == PrimitiveType::plane) {
    m.type(msg::PRIMITIVE_PLANE);
    m.coefficients({p.normal_S.x(), p.normal_S.y(), p.normal_S.z(), p.offset_m});
    m.extent(msg::to_msg(Eigen::Vector3d(p.extent_m.x(), p.extent_m.y(), 0.0)));
    for (const auto& h : p.hull_P) {
      msg::Point2 q;
      q.x(h.x());
      q.y(h.y());
      m.hull().push_back(q);
    }
  } else {
    m.type(msg::PRIMITIVE_CYLINDER);
    m.coefficients({p.axis_point_S.x(), p.axis_point_S.y(), p.axis_point_S.z(), p.axis_S.x(),
                    p.axis_S.y(), p.axis_S.z(), p.radius_m});
    m.extent(msg::to_msg(Eigen::Vector3d(2 * p.radius_m, 2 * p.radius_m, p.length_m)));
    m.radius(p.radius_m);
    m.length(p.length_m);
  }
  m.area(p.area_m2);
  m.inlier_count(static_cast<uint32_t>(p.inliers));
  m.rms_error(p.rms_m);
  m.gravity_relation(relation(p.gravity));
  m.angle_to_up_deg(p.angle_to_up_deg);
  return m;
}

msg::Primitives to_msg(const SegmentationResult& r, const msg::Header& source,
                       const Eigen::Vector3d& up_S, const std::optional<RobotPose>& pose) {
  msg::Primitives out;
  out.header(source);
  out.has_robot_pose(pose.has_value());
  if (pose) {
    out.X_WS(msg::to_msg(pose->X_WS));
    out.X_SC(msg::to_msg(pose->X_SC));
  }
  out.up(msg::to_msg(Eigen::Vector3d(up_S.normalized())));
  out.input_points(static_cast<uint32_t>(r.input_points));
  out.valid_points(static_cast<uint32_t>(r.valid_points));
  out.processing_ms(r.timing.total);
  for (const auto& p : r.primitives) out.primitives().push_back(to_msg(p));
  return out;
}

}  // namespace afford::perception
