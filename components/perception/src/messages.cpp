#include <afford/perception/messages.hpp>

#include <fmt/format.h>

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

msg::Vector3 vec(const Eigen::Vector3d& v) {
  msg::Vector3 o;
  o.x(v.x());
  o.y(v.y());
  o.z(v.z());
  return o;
}

msg::Pose pose(const Eigen::Isometry3d& X) {
  msg::Pose p;
  p.position(vec(X.translation()));
  const Eigen::Quaterniond q(X.linear());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  p.orientation().w(q.w());
  return p;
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

msg::Primitives to_msg(const SegmentationResult& r, const msg::Header& source,
                       const Eigen::Vector3d& up_S) {
  msg::Primitives out;
  out.header(source);
  out.up(vec(up_S.normalized()));
  out.input_points(static_cast<uint32_t>(r.input_points));
  out.valid_points(static_cast<uint32_t>(r.valid_points));
  out.processing_ms(r.timing.total);
  for (const auto& p : r.primitives) {
    msg::Primitive m;
    m.id(static_cast<uint32_t>(p.id));
    m.pose(pose(p.X_SP));
    if (p.type == PrimitiveType::plane) {
      m.type(msg::PRIMITIVE_PLANE);
      m.coefficients({p.normal_S.x(), p.normal_S.y(), p.normal_S.z(), p.offset_m});
      m.extent(vec(Eigen::Vector3d(p.extent_m.x(), p.extent_m.y(), 0.0)));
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
      m.extent(vec(Eigen::Vector3d(2 * p.radius_m, 2 * p.radius_m, p.length_m)));
      m.radius(p.radius_m);
      m.length(p.length_m);
    }
    m.area(p.area_m2);
    m.inlier_count(static_cast<uint32_t>(p.inliers));
    m.rms_error(p.rms_m);
    m.gravity_relation(relation(p.gravity));
    m.angle_to_up_deg(p.angle_to_up_deg);
    out.primitives().push_back(std::move(m));
  }
  return out;
}

}  // namespace afford::perception
