#include <afford/sim/contact.hpp>

#include <algorithm>
#include <cmath>

namespace afford::sim {
namespace {

constexpr int kBisections = 60;  // 2^-60 of the travel: far below any tolerance of the contact

}  // namespace

double signed_distance(const Object& o, const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_W,
                       Eigen::Vector3d* n_W) {
  const Eigen::Vector3d p = X_WO.inverse() * p_W;
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();
  double d = 0;
  switch (o.shape) {
    case Shape::box:
    case Shape::plane: {
      // A plane is a box of no thickness (its x, y edges given).
      const Eigen::Vector3d h = o.shape == Shape::box
                                    ? Eigen::Vector3d(o.size / 2)
                                    : Eigen::Vector3d(o.size.x() / 2, o.size.y() / 2, 0.0);
      const Eigen::Vector3d q = p.cwiseAbs() - h;
      if (q.maxCoeff() > 0) {
        const Eigen::Vector3d outside = q.cwiseMax(0.0);
        d = outside.norm();
        n_O = outside.cwiseProduct(p.cwiseSign()).normalized();
      } else {
        int axis = 0;
        d = q.maxCoeff(&axis);  // inside: the nearest face
        n_O = Eigen::Vector3d::Zero();
        n_O[axis] = p[axis] >= 0 ? 1.0 : -1.0;
      }
      break;
    }
    case Shape::cylinder: {
      const Eigen::Vector2d r(p.x(), p.y());
      const double radial = r.norm() - o.radius;
      const double axial = std::abs(p.z()) - o.length / 2;
      const Eigen::Vector3d radial_dir = r.norm() > 1e-12
                                             ? Eigen::Vector3d(r.x(), r.y(), 0).normalized()
                                             : Eigen::Vector3d::UnitX();
      const Eigen::Vector3d axial_dir(0, 0, p.z() >= 0 ? 1.0 : -1.0);
      if (radial > 0 && axial > 0) {
        d = std::hypot(radial, axial);
        n_O = (radial * radial_dir + axial * axial_dir).normalized();
      } else if (radial > axial) {
        d = radial;
        n_O = radial_dir;
      } else {
        d = axial;
        n_O = axial_dir;
      }
      break;
    }
  }
  if (n_W) *n_W = X_WO.linear() * n_O;
  return d;
}

ContactSim::ContactSim(const Scene& scene, ContactParams params) : scene_(scene), params_(params) {}

Contact ContactSim::against(const Object& o, const Eigen::Vector3d& p_W) const {
  const double k = params_.contact_stiffness_n_per_m, r = params_.probe_radius_m;
  // The contact with the object displaced by s (m along the push, or rad about the hinge).
  const auto evaluate = [&](const Eigen::Isometry3d& X_WO) {
    Contact c;
    Eigen::Vector3d n;
    const double sd = signed_distance(o, X_WO, p_W, &n);
    c.penetration_m = r - sd;
    if (c.penetration_m <= 0) return c;
    c.touching = true;
    c.object = o.name;
    c.n_W = n;
    c.p_W = p_W - sd * n;
    c.f_W = k * c.penetration_m * n;
    return c;
  };
  Contact rest = evaluate(o.X_WO);
  if (!rest.touching || o.physics.kind == Physics::Kind::fixed) return rest;
  const auto& ph = o.physics;
  const double travel = ph.max_travel > 0 ? ph.max_travel : 1e3;  // 0: unlimited
  // The pose of the object displaced by s, and the spring's resistance there (N, or N m).
  Eigen::Vector3d dir_W, axis_W, hinge_W;
  double sign = 1;
  if (ph.kind == Physics::Kind::movable) {
    dir_W = -rest.n_W;  // it slides away from the hand, along the push
  } else {
    axis_W = o.X_WO.linear() * ph.hinge_axis_O.normalized();
    hinge_W = o.X_WO * ph.hinge_point_O;
    // Turn the way the hand's push (-f_W: f_W is the force on the hand) turns it.
    sign = ((rest.p_W - hinge_W).cross(-rest.f_W)).dot(axis_W) >= 0 ? 1.0 : -1.0;
  }
  const auto displaced = [&](double s) {
    Eigen::Isometry3d X = o.X_WO;
    if (ph.kind == Physics::Kind::movable) {
      X.pretranslate(s * dir_W);
    } else {
      const Eigen::Isometry3d turn = Eigen::Translation3d(hinge_W) *
                                     Eigen::AngleAxisd(sign * s, axis_W) *
                                     Eigen::Translation3d(-hinge_W);
      X = turn * X;
    }
    return X;
  };
  // Equilibrium: the spring's resistance at s equals what the contact force pushes with at s.
  // g(s) = push(s) - spring(s) falls with s (the surface moves away, the spring winds up).
  const auto g = [&](double s, Contact* out) {
    const Contact c = evaluate(displaced(s));
    // What the hand's push (-f_W) does along the object's freedom: a force along dir_W, or a
    // torque about the hinge in the turning direction.
    double push = 0;
    if (c.touching)
      push = ph.kind == Physics::Kind::movable
                 ? (-c.f_W).dot(dir_W)
                 : sign * ((c.p_W - hinge_W).cross(-c.f_W)).dot(axis_W);
    if (out) *out = c;
    return push - ph.stiffness * s;
  };
  Contact c;
  if (g(travel, &c) > 0) {  // still pushing at the end of its travel: it stops there
    c.displacement = travel;
    c.at_travel_limit = true;
    return c;
  }
  double lo = 0, hi = travel;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid, nullptr) > 0 ? lo : hi) = mid;
  }
  g(hi, &c);
  c.displacement = hi;
  if (!c.touching) {  // a free object (no spring) ends just out of contact: report the touch
    c.touching = true;
    c.object = o.name;
  }
  return c;
}

Contact ContactSim::at(const Eigen::Vector3d& p_W) const {
  Contact best;
  for (const auto& o : scene_.objects) {
    const Contact c = against(o, p_W);
    if (c.touching && (!best.touching || c.f_W.norm() > best.f_W.norm())) best = c;
  }
  return best;
}

Eigen::Matrix<double, 6, 1> ContactSim::wrench_at_sensor(const Contact& c,
                                                         const Eigen::Isometry3d& X_WS) {
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  if (!c.touching) return w;
  const Eigen::Matrix3d R_SW = X_WS.linear().transpose();
  w.head<3>() = R_SW * c.f_W;
  w.tail<3>() = R_SW * (c.p_W - X_WS.translation()).cross(c.f_W);
  return w;
}

}  // namespace afford::sim
