#include <afford/memory/memory.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <afford/perception/outline.hpp>

namespace afford::memory {

namespace bg = boost::geometry;
using perception::Primitive;
using perception::PrimitiveType;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>;

namespace {

double deg_to_rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}

// An occluder must cross the line of sight at least this far before the stored point, so that the
// surface itself (re-perceived with noise: the perception's RMS is a few mm) never hides itself.
constexpr double kOcclusionMarginM = 0.05;

bool finite_pose(const Eigen::Isometry3d& X) {
  return X.matrix().allFinite();
}

bool finite_primitive(const Primitive& p) {
  bool ok = finite_pose(p.X_SP) && p.centroid_S.allFinite() && std::isfinite(p.rms_m);
  if (p.type == PrimitiveType::plane)
    ok = ok && p.normal_S.allFinite() && std::isfinite(p.offset_m) && p.normal_S.norm() > 0.5;
  else
    ok = ok && p.axis_S.allFinite() && p.axis_point_S.allFinite() && std::isfinite(p.radius_m) &&
         std::isfinite(p.length_m) && p.axis_S.norm() > 0.5;
  for (const auto& h : p.hull_P) ok = ok && h.allFinite();
  return ok;
}

// A plane's hull as a polygon in its own frame's xy.
BPolygon hull_polygon(const Primitive& plane) {
  BPolygon hull;
  for (const auto& h : plane.hull_P) bg::append(hull.outer(), BPoint(h.x(), h.y()));
  bg::correct(hull);
  return hull;
}

// A plane's hull (in W) as a polygon in the xy of another plane's frame P (X_WP).
BPolygon polygon_in(const Eigen::Isometry3d& X_WP, const std::vector<Eigen::Vector3d>& hull_W) {
  BPolygon poly;
  const Eigen::Isometry3d X_PW = X_WP.inverse();
  for (const auto& q : hull_W) {
    const Eigen::Vector3d q_P = X_PW * q;
    bg::append(poly.outer(), BPoint(q_P.x(), q_P.y()));
  }
  bg::correct(poly);  // closed and oriented as Boost.Geometry wants
  return poly;
}

// How far a new plane is from a stored one (m), or nullopt when they are not the same surface.
std::optional<double> plane_match(const Primitive& e, const Primitive& f, const MemoryOptions& o) {
  if (e.normal_S.dot(f.normal_S) < std::cos(deg_to_rad(o.normal_tolerance_deg)))
    return std::nullopt;
  const double d_fe = std::abs(e.normal_S.dot(f.centroid_S) + e.offset_m);
  const double d_ef = std::abs(f.normal_S.dot(e.centroid_S) + f.offset_m);
  if (std::max(d_fe, d_ef) > o.plane_distance_m) return std::nullopt;
  const auto he = hull_polygon(e);
  const auto hf = polygon_in(e.X_SP, perception::hull_points(f));
  if (he.outer().size() < 4 || hf.outer().size() < 4) return std::nullopt;  // no area
  const double gap = bg::intersects(he, hf) ? 0.0 : bg::distance(he, hf);
  if (gap > o.overlap_gap_m) return std::nullopt;
  return std::max(d_fe, d_ef) + gap;
}

// The same for cylinders: axes parallel and near, axis segments overlapping, radii alike; or one
// inside the other (its axis within the other's radius, the segments overlapping): two solids
// cannot be nested, so that is one bar fitted badly once (a radius twice the true one, seen under
// load), whatever the radii.
std::optional<double> cylinder_match(const Primitive& e, const Primitive& f,
                                     const MemoryOptions& o) {
  if (std::abs(e.axis_S.dot(f.axis_S)) < std::cos(deg_to_rad(o.normal_tolerance_deg)))
    return std::nullopt;
  const auto off_axis = [](const Primitive& a, const Eigen::Vector3d& q) {
    const Eigen::Vector3d d = q - a.axis_point_S;
    return (d - d.dot(a.axis_S) * a.axis_S).norm();
  };
  const double dist = std::max(off_axis(e, f.axis_point_S), off_axis(f, e.axis_point_S));
  if (dist > o.axis_distance_m) return std::nullopt;
  const double s = std::abs(e.axis_S.dot(f.axis_point_S - e.axis_point_S));
  const double gap = s - 0.5 * (e.length_m + f.length_m);  // < 0: the segments overlap
  if (gap > o.overlap_gap_m) return std::nullopt;
  const bool nested = gap < 0 && dist < std::max(e.radius_m, f.radius_m);
  if (!nested && std::abs(e.radius_m - f.radius_m) > o.radius_tolerance_m) return std::nullopt;
  return dist + std::max(0.0, gap);
}

// A unit vector orthogonal to z, as near to hint as can be.
Eigen::Vector3d orthogonal_to(const Eigen::Vector3d& z, const Eigen::Vector3d& hint) {
  Eigen::Vector3d x = hint - hint.dot(z) * z;
  return x.norm() < 1e-9 ? z.unitOrthogonal() : x.normalized();
}

void fuse_plane(Primitive& e, const Primitive& f, double w_e) {
  const double W = w_e + 1.0;
  const Eigen::Vector3d n = (w_e * e.normal_S + f.normal_S).normalized();
  const Eigen::Vector3d c = (w_e * e.centroid_S + f.centroid_S) / W;
  auto points = perception::hull_points(e);
  const auto more = perception::hull_points(f);
  points.insert(points.end(), more.begin(), more.end());
  perception::set_outline(e, perception::planar_outline(points, c, n, e.X_SP.linear().col(0)));
  e.normal_S = n;
  e.offset_m = -n.dot(c);
  e.centroid_S = c;
}

void fuse_cylinder(Primitive& e, const Primitive& f, double w_e) {
  const double W = w_e + 1.0;
  const Eigen::Vector3d a_f = e.axis_S.dot(f.axis_S) < 0 ? -f.axis_S : f.axis_S;
  const Eigen::Vector3d a = (w_e * e.axis_S + a_f).normalized();
  const Eigen::Vector3d p0 = (w_e * e.axis_point_S + f.axis_point_S) / W;
  double lo = 0, hi = 0;
  bool first = true;
  for (const Primitive* c : {static_cast<const Primitive*>(&e), &f}) {
    for (const double end : {-0.5, 0.5}) {
      const double s = a.dot(c->axis_point_S + end * c->length_m * c->axis_S - p0);
      lo = first ? s : std::min(lo, s);
      hi = first ? s : std::max(hi, s);
      first = false;
    }
  }
  e.radius_m = (w_e * e.radius_m + f.radius_m) / W;
  e.axis_S = a;
  e.axis_point_S = p0 + 0.5 * (lo + hi) * a;
  e.length_m = hi - lo;
  e.extent_m = Eigen::Vector2d(2 * e.radius_m, 2 * e.radius_m);
  e.area_m2 = 2 * std::numbers::pi * e.radius_m * e.length_m;
  e.arc_deg = std::max(e.arc_deg, f.arc_deg);
  e.centroid_S = (w_e * e.centroid_S + f.centroid_S) / W;
  const Eigen::Vector3d x = orthogonal_to(a, e.X_SP.linear().col(0));
  e.X_SP.linear() << x, a.cross(x), a;
  e.X_SP.translation() = e.axis_point_S;
}

// The points by which a stored primitive is looked for in a view: hull vertices, axis ends.
std::vector<Eigen::Vector3d> view_points(const Primitive& p_W) {
  if (p_W.type == PrimitiveType::plane) return perception::hull_points(p_W);
  return {p_W.axis_point_S - 0.5 * p_W.length_m * p_W.axis_S,
          p_W.axis_point_S + 0.5 * p_W.length_m * p_W.axis_S};
}

bool in_image(const Eigen::Vector3d& q_C, const ViewModel& v) {
  const double r = q_C.norm();
  if (q_C.z() <= 0 || r < v.min_range_m || r > v.max_range_m) return false;
  const double u = v.fx * q_C.x() / q_C.z() + v.cx, w = v.fy * q_C.y() / q_C.z() + v.cy;
  return u >= 0 && u <= v.width - 1 && w >= 0 && w <= v.height - 1;
}

// Whether a plane of the frame (its hull: hull_polygon) crosses the line of sight from o to q
// before q.
bool occludes(const Primitive& plane_W, const BPolygon& hull, const Eigen::Vector3d& o,
              const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q - o;
  const double len = d.norm(), denom = plane_W.normal_S.dot(d);
  if (std::abs(denom) < 1e-9 || len < 1e-9) return false;
  const double t = -(plane_W.normal_S.dot(o) + plane_W.offset_m) / denom;
  if (t <= 0 || t * len > len - kOcclusionMarginM) return false;
  const Eigen::Vector3d x_P = plane_W.X_SP.inverse() * (o + t * d);
  return bg::within(BPoint(x_P.x(), x_P.y()), hull);
}

// A best pose this near a narrowed region still seeds its IK (the grid of the maps' poses).
constexpr double kHintToleranceM = 0.02, kHintToleranceRad = 0.05;

// A region's position bounds (in its frame w: x, y on a plane, z along a cylinder's axis; an axis
// of no extent stays as it is) narrowed to radius_m around p_w (clamped into them first: a
// contact a little outside the perceived outline).
void narrow_to(affordances::Tsr& tsr, const Eigen::Vector3d& p_w, double radius_m) {
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = tsr.bounds(axis, 0), hi = tsr.bounds(axis, 1);
    const double c = std::clamp(p_w[axis], lo, hi);
    tsr.bounds(axis, 0) = std::max(lo, c - radius_m);
    tsr.bounds(axis, 1) = std::min(hi, c + radius_m);
  }
}

}  // namespace

const char* to_string(Verification v) {
  switch (v) {
    case Verification::verified:
      return "verified";
    case Verification::rejected:
      return "rejected";
    case Verification::unverified:
      break;
  }
  return "unverified";
}

Verification verification_from_string(const std::string& s) {
  for (const auto v : {Verification::unverified, Verification::verified, Verification::rejected})
    if (s == to_string(v)) return v;
  throw std::invalid_argument(
      fmt::format("verification state '{}': expected 'unverified', 'verified' or 'rejected'", s));
}

bool in_view(const Primitive& p_W, const Eigen::Isometry3d& X_WC, const ViewModel& v,
             const std::vector<Primitive>& occluders_W) {
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const Eigen::Vector3d o = X_WC.translation();
  if (p_W.type == PrimitiveType::plane) {
    const Eigen::Vector3d sight = (p_W.centroid_S - o).normalized();
    if (-sight.dot(p_W.normal_S) < std::cos(deg_to_rad(v.max_incidence_deg))) return false;
  }
  const auto points = view_points(p_W);
  if (points.empty()) return false;
  for (const auto& q : points)
    if (!in_image(X_CW * q, v)) return false;
  for (const auto& occ : occluders_W) {
    if (occ.type != PrimitiveType::plane) continue;
    const auto hull = hull_polygon(occ);
    for (const auto& q : points)
      if (occludes(occ, hull, o, q)) return false;
  }
  return true;
}

AffordanceMemory::AffordanceMemory(MemoryOptions o) : options_(o) {
  if (!(o.normal_tolerance_deg > 0 && o.plane_distance_m > 0 && o.overlap_gap_m >= 0 &&
        o.axis_distance_m > 0 && o.radius_tolerance_m > 0))
    throw std::invalid_argument("memory: the association tolerances must be > 0");
  if (o.fusion_window < 1 || o.forget_after_misses < 1)
    throw std::invalid_argument("memory: fusion_window and forget_after_misses must be >= 1");
}

std::optional<size_t> AffordanceMemory::associate(const Primitive& p_W) const {
  std::optional<size_t> best;
  double best_score = 0;
  for (size_t i = 0; i < primitives_.size(); ++i) {
    const auto& e = primitives_[i].p_W;
    if (e.type != p_W.type) continue;
    const auto score = e.type == PrimitiveType::plane ? plane_match(e, p_W, options_)
                                                      : cylinder_match(e, p_W, options_);
    if (score && (!best || *score < best_score)) {
      best = i;
      best_score = *score;
    }
  }
  return best;
}

void AffordanceMemory::fuse(PrimitiveEntry& e, const Primitive& p_W, double stamp_s) const {
  const double w_e = std::min(e.observations, options_.fusion_window);
  if (p_W.type == PrimitiveType::plane)
    fuse_plane(e.p_W, p_W, w_e);
  else
    fuse_cylinder(e.p_W, p_W, w_e);
  e.p_W.rms_m = (w_e * e.p_W.rms_m + p_W.rms_m) / (w_e + 1.0);
  e.p_W.inliers = p_W.inliers;  // the last view's
  e.p_W.gravity = p_W.gravity;
  e.p_W.angle_to_up_deg = p_W.angle_to_up_deg;
  ++e.observations;
  e.misses = 0;
  e.last_seen_s = stamp_s;
}

namespace {

void validate(const Frame& f) {
  if (!finite_pose(f.X_WS) || !finite_pose(f.X_SC) || !std::isfinite(f.stamp_s))
    throw std::invalid_argument("memory: the frame's pose (X_WS, X_SC) or stamp is not finite");
  for (const auto& p : f.primitives_C)
    if (!finite_primitive(p))
      throw std::invalid_argument(
          fmt::format("memory: primitive {} of the frame is not finite", p.id));
  for (const auto& h : f.hypotheses_S) {
    const bool known = std::any_of(f.primitives_C.begin(), f.primitives_C.end(),
                                   [&](const Primitive& p) { return p.id == h.primitive; });
    if (!known)
      throw std::invalid_argument(fmt::format(
          "memory: hypothesis {} names primitive {}, which the frame lacks", h.id, h.primitive));
  }
}

}  // namespace

UpdateReport AffordanceMemory::update(const Frame& f) {
  validate(f);
  UpdateReport r;
  const Eigen::Isometry3d X_WC = f.X_WS * f.X_SC;
  std::vector<bool> seen(primitives_.size(), false);
  for (const auto& p_C : f.primitives_C) {
    const Primitive p_W = perception::expressed_in(p_C, X_WC);
    const auto match = associate(p_W);
    if (match) {
      fuse(primitives_[*match], p_W, f.stamp_s);
      seen[*match] = true;
      r.primitive_ids[p_C.id] = primitives_[*match].id;
      ++r.fused;
    } else {
      PrimitiveEntry e{next_primitive_id_++, p_W, 1, 0, f.stamp_s, f.stamp_s};
      e.p_W.id = static_cast<int>(e.id);
      primitives_.push_back(std::move(e));
      seen.push_back(true);
      r.primitive_ids[p_C.id] = primitives_.back().id;
      ++r.added;
    }
  }
  merge_matching(seen, r);
  update_hypotheses(f, r);
  forget_unseen(f, seen, r);
  ++updates_;
  return r;
}

void AffordanceMemory::merge_matching(std::vector<bool>& seen, UpdateReport& r) {
  for (size_t i = 0; i < primitives_.size(); ++i) {
    for (size_t j = i + 1; j < primitives_.size();) {
      const auto& a = primitives_[i].p_W;
      const auto& b = primitives_[j].p_W;
      const bool match = a.type == b.type && (a.type == PrimitiveType::plane
                                                  ? plane_match(a, b, options_).has_value()
                                                  : cylinder_match(a, b, options_).has_value());
      if (!match) {
        ++j;
        continue;
      }
      merge_into(i, j, r);
      seen[i] = seen[i] || seen[j];
      seen.erase(seen.begin() + static_cast<std::ptrdiff_t>(j));
      j = i + 1;  // the grown entry may now match one it did not
    }
  }
}

void AffordanceMemory::merge_into(size_t i, size_t j, UpdateReport& r) {
  auto& e = primitives_[i];
  const auto& f = primitives_[j];
  const double w_e = static_cast<double>(e.observations) / std::max(1, f.observations);
  if (e.p_W.type == PrimitiveType::plane)
    fuse_plane(e.p_W, f.p_W, w_e);
  else
    fuse_cylinder(e.p_W, f.p_W, w_e);
  e.observations += f.observations;
  e.misses = std::min(e.misses, f.misses);
  e.first_seen_s = std::min(e.first_seen_s, f.first_seen_s);
  e.last_seen_s = std::max(e.last_seen_s, f.last_seen_s);
  for (auto& [frame_id, memory_id] : r.primitive_ids)
    if (memory_id == f.id) memory_id = e.id;
  // The other's hypotheses move to e; where both have one (same affordance and end effector), the
  // one touch decided stays (its id is the one the results named), else e's.
  const auto decided = [](const HypothesisEntry& h) { return h.state != Verification::unverified; };
  std::vector<uint32_t> dropped;
  for (auto& h : hypotheses_) {
    if (h.primitive_id != f.id) continue;
    const auto twin = std::find_if(hypotheses_.begin(), hypotheses_.end(), [&](const auto& g) {
      return g.primitive_id == e.id && g.h_S.affordance == h.h_S.affordance &&
             g.h_S.end_effector == h.h_S.end_effector;
    });
    if (twin != hypotheses_.end() && !(decided(h) && !decided(*twin))) {
      dropped.push_back(h.id);
      continue;
    }
    if (twin != hypotheses_.end()) dropped.push_back(twin->id);
    h.primitive_id = e.id;
    h.h_S.primitive = static_cast<int>(e.id);
  }
  std::erase_if(hypotheses_, [&](const HypothesisEntry& h) {
    return std::find(dropped.begin(), dropped.end(), h.id) != dropped.end();
  });
  primitives_.erase(primitives_.begin() + static_cast<std::ptrdiff_t>(j));
  ++r.merged;
}

void AffordanceMemory::update_hypotheses(const Frame& f, UpdateReport& r) {
  for (const auto& h : f.hypotheses_S) {
    const uint32_t pid = r.primitive_ids.at(h.primitive);
    auto it = std::find_if(hypotheses_.begin(), hypotheses_.end(), [&](const HypothesisEntry& e) {
      return e.primitive_id == pid && e.h_S.affordance == h.affordance &&
             e.h_S.end_effector == h.end_effector;
    });
    if (it == hypotheses_.end()) {
      HypothesisEntry e;
      e.id = next_hypothesis_id_++;
      e.primitive_id = pid;
      e.first_seen_s = f.stamp_s;
      hypotheses_.push_back(std::move(e));
      it = std::prev(hypotheses_.end());
      ++r.hypotheses_added;
    }
    it->h_S = h;
    it->h_S.id = static_cast<int>(it->id);
    it->h_S.primitive = static_cast<int>(pid);
    it->X_WS = f.X_WS;
    ++it->observations;
    it->last_seen_s = f.stamp_s;
  }
}

void AffordanceMemory::forget_unseen(const Frame& f, const std::vector<bool>& seen,
                                     UpdateReport& r) {
  const Eigen::Isometry3d X_WC = f.X_WS * f.X_SC;
  std::vector<Primitive> occluders_W;
  for (const auto& p_C : f.primitives_C)
    if (p_C.type == PrimitiveType::plane)
      occluders_W.push_back(perception::expressed_in(p_C, X_WC));
  std::vector<uint32_t> gone;
  for (size_t i = 0; i < primitives_.size(); ++i) {
    auto& e = primitives_[i];
    if (seen[i] || !in_view(e.p_W, X_WC, options_.view, occluders_W)) continue;
    if (++e.misses >= options_.forget_after_misses) gone.push_back(e.id);
  }
  if (gone.empty()) return;
  const auto is_gone = [&](uint32_t id) {
    return std::find(gone.begin(), gone.end(), id) != gone.end();
  };
  std::erase_if(primitives_, [&](const PrimitiveEntry& e) { return is_gone(e.id); });
  std::erase_if(hypotheses_, [&](const HypothesisEntry& e) { return is_gone(e.primitive_id); });
  r.forgotten = static_cast<int>(gone.size());
}

bool AffordanceMemory::apply(const VerificationRecord& v) {
  auto it = std::find_if(hypotheses_.begin(), hypotheses_.end(),
                         [&](const HypothesisEntry& e) { return e.id == v.hypothesis_id; });
  if (it == hypotheses_.end()) return false;
  ++it->tries;
  it->last = v;
  // An aborted try (the robot could not plan it, the sensor went stale) decides nothing.
  if (v.decision != Verification::unverified) it->state = v.decision;
  return true;
}

const HypothesisEntry* AffordanceMemory::hypothesis(uint32_t id) const {
  for (const auto& e : hypotheses_)
    if (e.id == id) return &e;
  return nullptr;
}

const PrimitiveEntry* AffordanceMemory::primitive(uint32_t id) const {
  for (const auto& e : primitives_)
    if (e.id == id) return &e;
  return nullptr;
}

std::vector<const HypothesisEntry*> AffordanceMemory::query(const Query& q) const {
  std::vector<const HypothesisEntry*> out;
  for (const auto& e : hypotheses_) {
    if (!q.affordance.empty() && e.h_S.affordance != q.affordance) continue;
    if (!q.end_effector.empty() && e.h_S.end_effector != q.end_effector) continue;
    if (q.reachable && e.h_S.reachable != *q.reachable) continue;
    if (q.state && e.state != *q.state) continue;
    out.push_back(&e);
  }
  return out;
}

std::vector<affordances::Hypothesis> AffordanceMemory::proposals(
    const Eigen::Isometry3d& X_WS_now) const {
  std::vector<affordances::Hypothesis> out;
  const Eigen::Isometry3d X_SW_now = X_WS_now.inverse();
  for (const auto& e : hypotheses_) {
    if (e.state == Verification::rejected) continue;
    const Eigen::Isometry3d X_S2S = X_SW_now * e.X_WS;  // its stance in the one asked for
    auto h = e.h_S;
    h.tsr.X_SW = X_S2S * h.tsr.X_SW;
    for (auto& b : h.best) b.X_SE = X_S2S * b.X_SE;
    // The region is the surface as fused over every view, not as the last view saw it (a tread
    // seen half at the last glance is whole in the memory; the foot needs all of it).
    if (const PrimitiveEntry* p = primitive(e.primitive_id))
      affordances::refit_region(h, perception::expressed_in(p->p_W, X_SW_now));
    if (e.state == Verification::verified && e.last && e.last->p_W_contact) {
      narrow_to(h.tsr, h.tsr.X_SW.inverse() * (X_SW_now * *e.last->p_W_contact), kVerifiedRadiusM);
      // The best poses outside the narrowed region are no hints for it (the IK seeded from them
      // and needed all its seeds for Fig. 10's step and grasp on a verified handrail).
      std::erase_if(h.best, [&](const auto& b) {
        return !affordances::in_region(h.tsr, b.X_SE, kHintToleranceM, kHintToleranceRad);
      });
    }
    h.verification = to_string(e.state);
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace afford::memory
