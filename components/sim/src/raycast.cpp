#include <afford/sim/raycast.hpp>

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace afford::sim {

namespace {

constexpr double kEps = 1e-12;
const char* const kBoxFace[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

}  // namespace

RayCaster::RayCaster(const Scene& scene) {
  for (const auto& o : scene.objects) {
    Entry e;
    e.shape = o.shape;
    e.R_WO = o.X_WO.linear();
    e.R_OW = e.R_WO.transpose();
    e.p_OW = -e.R_OW * o.X_WO.translation();
    e.half = o.shape == Shape::cylinder ? Eigen::Vector3d(o.radius, o.radius, 0.5 * o.length)
                                        : 0.5 * o.size;
    e.centre_W = o.X_WO.translation();
    e.bound_radius = e.half.norm();
    entries_.push_back(e);
  }
}

namespace {

// Where a ray o + t d (in an object's frame O) enters its shape: t, the face, the normal there.
struct LocalHit {
  double t = std::numeric_limits<double>::infinity();
  int face = -1;  // -1: missed
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
};

// Slab method: the entering face is the one whose slab is entered last.
LocalHit hit_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& half) {
  LocalHit h;
  double t0 = -std::numeric_limits<double>::infinity(),
         t1 = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < kEps) {
      if (std::abs(o[k]) > half[k]) return h;  // parallel to the slab and outside it
      continue;
    }
    double a = (-half[k] - o[k]) / d[k], b = (half[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      axis = k;
    }
    t1 = std::min(t1, b);
  }
  if (t0 <= t1 && t0 > 0 && axis >= 0) {
    h.t = t0;
    const double s = d[axis] > 0 ? -1.0 : 1.0;  // the face the ray enters faces against it
    h.n_O[axis] = s;
    h.face = 2 * axis + (s > 0 ? 0 : 1);
  }
  return h;
}

// A rectangle in O's xy plane, of half sizes half.x, half.y.
LocalHit hit_plane(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                   const Eigen::Vector3d& half) {
  LocalHit h;
  if (std::abs(d.z()) <= kEps) return h;
  const double tp = -o.z() / d.z();
  const Eigen::Vector3d p = o + tp * d;
  if (tp > 0 && std::abs(p.x()) <= half.x() && std::abs(p.y()) <= half.y()) {
    h.t = tp;
    h.face = 0;
    h.n_O = Eigen::Vector3d(0, 0, d.z() > 0 ? -1.0 : 1.0);
  }
  return h;
}

// A cylinder about O's z, radius half.x, half length half.z: its side (face 0), its caps (1, 2).
LocalHit hit_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                      const Eigen::Vector3d& half) {
  LocalHit h;
  const double r = half.x(), hz = half.z();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > kEps) {
    const double b = 2 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double tl = (-b - std::sqrt(disc)) / (2 * a);  // the near intersection (outside)
      const double z = o.z() + tl * d.z();
      if (tl > 0 && std::abs(z) <= hz) {
        h.t = tl;
        h.face = 0;
        const Eigen::Vector3d p = o + tl * d;
        h.n_O = Eigen::Vector3d(p.x(), p.y(), 0).normalized();
      }
    }
  }
  if (std::abs(d.z()) <= kEps) return h;
  for (int cap = 0; cap < 2; ++cap) {
    const double zc = cap == 0 ? hz : -hz;
    const double tp = (zc - o.z()) / d.z();
    const Eigen::Vector3d p = o + tp * d;
    // Only the cap facing the ray can be entered from outside.
    if (tp > 0 && tp < h.t && p.x() * p.x() + p.y() * p.y() <= r * r && d.z() * zc < 0) {
      h.t = tp;
      h.face = cap == 0 ? 1 : 2;
      h.n_O = Eigen::Vector3d(0, 0, cap == 0 ? 1.0 : -1.0);
    }
  }
  return h;
}

}  // namespace

bool RayCaster::cast(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W, double t_max,
                     Hit* hit) const {
  double best = t_max;
  bool found = false;
  const double dd = d_W.squaredNorm();
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    // Bounding sphere: skip objects the ray passes farther than their radius, or behind the best.
    const Eigen::Vector3d oc = e.centre_W - o_W;
    const double tc = oc.dot(d_W) / dd;
    const double miss2 = (oc - tc * d_W).squaredNorm();
    if (miss2 > e.bound_radius * e.bound_radius) continue;
    if ((tc - e.bound_radius / std::sqrt(dd)) > best) continue;
    const Eigen::Vector3d o = e.R_OW * o_W + e.p_OW;
    const Eigen::Vector3d d = e.R_OW * d_W;
    const LocalHit h = e.shape == Shape::box     ? hit_box(o, d, e.half)
                       : e.shape == Shape::plane ? hit_plane(o, d, e.half)
                                                 : hit_cylinder(o, d, e.half);
    if (h.face >= 0 && h.t < best) {
      best = h.t;
      found = true;
      if (hit) {
        hit->t = h.t;
        hit->n_W = e.R_WO * h.n_O;
        hit->object = static_cast<int>(i);
        hit->face = h.face;
      }
    }
  }
  return found;
}

std::vector<PlanarFace> planar_faces(const Scene& scene) {
  std::vector<PlanarFace> out;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const Eigen::Matrix3d& R = o.X_WO.linear();
    const Eigen::Vector3d& c = o.X_WO.translation();
    const auto add = [&](int face, const Eigen::Vector3d& n_O, double offset,
                         const Eigen::Vector2d& size, double area, const std::string& tag) {
      PlanarFace f;
      f.object = static_cast<int>(i);
      f.face = face;
      f.name = fmt::format("{}/{}", o.name, tag);
      f.n_W = R * n_O;
      f.p_W = c + R * (n_O * offset);
      f.area_m2 = area;
      f.size = size;
      out.push_back(f);
    };
    if (o.shape == Shape::box) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d size(o.size[(k + 1) % 3], o.size[(k + 2) % 3]);
        for (int s = 0; s < 2; ++s) {
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[k] = s == 0 ? 1.0 : -1.0;
          add(2 * k + s, n, 0.5 * o.size[k], size, size.prod(), kBoxFace[2 * k + s]);
        }
      }
    } else if (o.shape == Shape::plane) {
      add(0, Eigen::Vector3d::UnitZ(), 0.0, o.size.head<2>(), o.size.x() * o.size.y(), "plane");
    } else {
      const double area = M_PI * o.radius * o.radius;
      const Eigen::Vector2d d(2 * o.radius, 2 * o.radius);
      add(1, Eigen::Vector3d::UnitZ(), 0.5 * o.length, d, area, "top");
      add(2, -Eigen::Vector3d::UnitZ(), 0.5 * o.length, d, area, "bottom");
    }
  }
  return out;
}

std::vector<CylinderSurface> cylinder_surfaces(const Scene& scene) {
  std::vector<CylinderSurface> out;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (o.shape != Shape::cylinder) continue;
    out.push_back({static_cast<int>(i), o.name, o.X_WO.translation(), o.X_WO.linear().col(2),
                   o.radius, o.length});
  }
  return out;
}

}  // namespace afford::sim
