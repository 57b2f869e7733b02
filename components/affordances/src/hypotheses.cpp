#include <afford/affordances/hypotheses.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace afford::affordances {

namespace {

using perception::Primitive;
using perception::PrimitiveType;

// The TCP offset T_we that puts the rule's end-effector axis along the region frame's z (the plane
// normal or the cylinder axis).
Eigen::Isometry3d eef_offset(int eef_axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (eef_axis == 1)
    T.linear() =
        Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  if (eef_axis == 0)
    T.linear() =
        Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return T;
}

// Whether a rule's hand wraps around a cylinder, its palm facing the axis: the TCP axis along the
// cylinder's axis is not the palm normal z.
bool wraps(const Primitive& p, const Rule& r) {
  return p.type == PrimitiveType::cylinder && r.along == Rule::Along::axis && r.eef_axis != 2;
}

Tsr make_tsr(const Primitive& p, const Rule& r, const Eigen::Isometry3d& X_SC) {
  Tsr t;
  t.X_SW = X_SC * p.X_SP;
  t.T_we = eef_offset(r.eef_axis);
  t.bounds.row(5) << -std::numbers::pi, std::numbers::pi;  // free rotation about the normal / axis
  if (p.type == PrimitiveType::plane) {
    // Eq. 7: anywhere on the plane's extent box, on its surface, flat on it.
    t.bounds.row(0) << -0.5 * p.extent_m.x(), 0.5 * p.extent_m.x();
    t.bounds.row(1) << -0.5 * p.extent_m.y(), 0.5 * p.extent_m.y();
  } else {
    // Along the axis, wrapped around it.
    t.bounds.row(2) << -0.5 * p.length_m, 0.5 * p.length_m;
    // The TCP lies on the palm's surface (Fig. 7, z out of the palm into the hand): a palm on the
    // cylinder's surface has it at the radius, z pointing away from the axis.
    if (wraps(p, r)) t.T_we.translation() = p.radius_m * t.T_we.linear().col(2);
  }
  return t;
}

// The same region with the axis the other way round (a cylinder's axis has no sign).
Tsr flipped(Tsr t) {
  t.X_SW = t.X_SW * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  return t;
}

}  // namespace

void refit_region(Hypothesis& h, const Primitive& p_S) {
  Tsr& t = h.tsr;
  if (p_S.type == PrimitiveType::plane) {
    t.X_SW = p_S.X_SP;
    t.bounds.row(0) << -0.5 * p_S.extent_m.x(), 0.5 * p_S.extent_m.x();
    t.bounds.row(1) << -0.5 * p_S.extent_m.y(), 0.5 * p_S.extent_m.y();
    h.outline_W = p_S.hull_P;  // W is P, as make_tsr has it
    return;
  }
  const bool was_flipped = t.X_SW.linear().col(2).dot(p_S.X_SP.linear().col(2)) < 0;
  t.X_SW = p_S.X_SP;
  if (was_flipped) t = flipped(t);
  t.bounds.row(2) << -0.5 * p_S.length_m, 0.5 * p_S.length_m;
  // A wrapping hand's TCP sits on the surface (make_tsr): at the refined radius now.
  if (t.T_we.translation().norm() > 0) t.T_we.translation() = p_S.radius_m * t.T_we.linear().col(2);
}

namespace {

// Poses of a wrapping hand on a cylinder's surface (Eq. 5's samples there): rings of TCPs at the
// radius, `spacing_m` apart along the axis (fewer for a long one: at most max_poses in all) and
// `step_rad` around it.
std::vector<Eigen::Isometry3d> ring_poses(const Tsr& t, double spacing_m, double step_rad,
                                          int max_poses) {
  const double length = t.bounds(2, 1) - t.bounds(2, 0);
  const int m = static_cast<int>(std::ceil(2 * std::numbers::pi / step_rad));
  const int n =
      std::clamp(static_cast<int>(std::floor(length / spacing_m)), 1, std::max(1, max_poses / m));
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < n; ++i) {
    const double z = t.bounds(2, 0) + (i + 0.5) * length / n;
    for (int j = 0; j < m; ++j) {
      out.push_back(t.X_SW * Eigen::Translation3d(0, 0, z) *
                    Eigen::AngleAxisd(2 * std::numbers::pi * j / m, Eigen::Vector3d::UnitZ()) *
                    t.T_we);
    }
  }
  return out;
}

bool point_in_polygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

}  // namespace

std::vector<Eigen::Vector3d> surface_points(const Primitive& p, double spacing, int max_points) {
  std::vector<Eigen::Vector3d> out;
  if (p.type == PrimitiveType::plane) {
    if (p.hull_P.size() < 3) return out;
    // A coarser grid for big planes, so that at most max_points remain.
    const double area_box = std::max(p.extent_m.x() * p.extent_m.y(), 1e-9);
    const double s = std::max(spacing, std::sqrt(area_box / std::max(1, max_points)));
    const int nx = std::max(1, static_cast<int>(std::floor(p.extent_m.x() / s))),
              ny = std::max(1, static_cast<int>(std::floor(p.extent_m.y() / s)));
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const Eigen::Vector2d q(-0.5 * p.extent_m.x() + (i + 0.5) * p.extent_m.x() / nx,
                                -0.5 * p.extent_m.y() + (j + 0.5) * p.extent_m.y() / ny);
        if (point_in_polygon(p.hull_P, q))
          out.push_back(p.X_SP * Eigen::Vector3d(q.x(), q.y(), 0.0));
      }
    }
  } else {
    const int n = std::clamp(static_cast<int>(std::floor(p.length_m / spacing)), 1, max_points);
    for (int i = 0; i < n; ++i) {
      const double z = -0.5 * p.length_m + (i + 0.5) * p.length_m / n;
      out.push_back(p.X_SP * Eigen::Vector3d(0.0, 0.0, z));
    }
  }
  return out;
}

bool in_region(const Tsr& t, const Eigen::Isometry3d& X_SE, double tol_m, double tol_rad) {
  const Eigen::Isometry3d X_WEp = t.X_SW.inverse() * X_SE * t.T_we.inverse();
  for (int i = 0; i < 3; ++i) {
    const double x = X_WEp.translation()[i];
    if (x < t.bounds(i, 0) - tol_m || x > t.bounds(i, 1) + tol_m) return false;
  }
  // X(d)'s rotation Rz(yaw) Ry(pitch) Rx(roll): its angles from the matrix (pitch within +-90 deg).
  const Eigen::Matrix3d& R = X_WEp.linear();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double rpy[3] = {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
  for (int i = 0; i < 3; ++i) {
    if (rpy[i] < t.bounds(3 + i, 0) - tol_rad || rpy[i] > t.bounds(3 + i, 1) + tol_rad)
      return false;
  }
  return true;
}

namespace {

using reachability::PoseCandidate;
using reachability::ReachabilityMap;

// The maps of one end effector: Eq. 5 on the stability map, Sec. 3.3's poses on the best one
// loaded (the fused M*S first; the stability map when there is no fused one).
struct EefMaps {
  const ReachabilityMap* stability = nullptr;
  const ReachabilityMap* poses = nullptr;
};

EefMaps maps_of(const reachability::MapStore& store, const std::string& end_effector) {
  EefMaps m;
  if (const auto* e = store.find(end_effector, "stability")) m.stability = e->map.get();
  if (const auto* e = store.find(end_effector, "")) m.poses = e->map.get();
  return m;
}

std::string describe(const EefMaps& m, const std::string& end_effector) {
  if (!m.stability && !m.poses) return fmt::format("no map of '{}'", end_effector);
  return fmt::format("Eq. 5: {}; poses: {}", m.stability ? "stability map" : "no stability map",
                     m.poses ? std::string(to_string(m.poses->header().kind)) + " map" : "none");
}

// Eq. 5 and the pose candidates at surface points, a TCP axis along each direction (planes; a
// cylinder's axis for a rule that does not wrap around it).
void rate_points(Hypothesis& h, const EefMaps& maps, const std::vector<Eigen::Vector3d>& points_S,
                 const std::vector<Eigen::Vector3d>& dirs_S, int eef_axis,
                 std::vector<PoseCandidate>& candidates) {
  for (const auto& d : dirs_S) {
    const reachability::AxisAlignment a{eef_axis, d};
    if (maps.stability) {
      const reachability::OrientationSet set(maps.stability->grid(), a);
      for (double v : reachability::best_qualities(*maps.stability, points_S, set))
        h.best_stability = std::max(h.best_stability, v);
    }
    if (maps.poses) {
      const reachability::OrientationSet set(maps.poses->grid(), a);
      const auto c = reachability::point_candidates(*maps.poses, points_S, set);
      candidates.insert(candidates.end(), c.begin(), c.end());
    }
  }
}

// Eq. 5 and the pose candidates of a hand wrapped around a cylinder: the TCP on the ring at the
// radius, for both directions of the axis; the region keeps the direction with the better
// stability.
void rate_ring(Hypothesis& h, const EefMaps& maps, const HypothesisOptions& o,
               std::vector<PoseCandidate>& candidates) {
  double step = reachability::orientation_step_rad(reachability::GridSpec{});
  for (const auto* m : {maps.stability, maps.poses})
    if (m) step = std::min(step, reachability::orientation_step_rad(m->grid().spec()));
  const Tsr variants[2] = {h.tsr, flipped(h.tsr)};
  double best[2] = {0.0, 0.0};
  std::vector<Eigen::Isometry3d> poses[2];
  for (int v = 0; v < 2; ++v) {
    poses[v] = ring_poses(variants[v], o.surface_resolution_m, step, o.max_points_per_primitive);
    if (!maps.stability) continue;
    for (const auto& X : poses[v]) best[v] = std::max(best[v], maps.stability->quality(X));
  }
  const int v = best[1] > best[0] ? 1 : 0;
  h.tsr = variants[v];
  h.best_stability = best[v];
  h.surface_points = static_cast<int>(poses[v].size());
  if (maps.poses) candidates = reachability::pose_candidates(*maps.poses, poses[v]);
}

// Sec. 3.3 per primitive and end effector: the k best of all its hypotheses' candidates, spread
// (one per map cell, a minimum distance apart); each hypothesis gets those inside its region.
void select_poses(std::vector<Hypothesis>& hs, std::size_t first,
                  const std::vector<std::vector<PoseCandidate>>& candidates,
                  const reachability::MapStore& store, const HypothesisOptions& o) {
  constexpr double kInRegionTol = 1e-6;  // m and rad: candidates are built inside their region
  std::vector<bool> done(hs.size() - first, false);
  for (std::size_t i = first; i < hs.size(); ++i) {
    if (done[i - first]) continue;
    std::vector<PoseCandidate> pooled;
    std::vector<int> point_of;  // the candidate's own point index
    std::vector<std::size_t> group;
    for (std::size_t j = i; j < hs.size(); ++j) {
      if (hs[j].end_effector != hs[i].end_effector) continue;
      done[j - first] = true;
      group.push_back(j);
      for (auto c : candidates[j - first]) {
        point_of.push_back(c.point);
        c.point = static_cast<int>(pooled.size());
        pooled.push_back(c);
      }
    }
    const auto maps = maps_of(store, hs[i].end_effector);
    if (!maps.poses) continue;
    for (const auto& c : reachability::select_spread(maps.poses->grid(), std::move(pooled),
                                                     o.best_k, o.min_pose_distance_m)) {
      for (std::size_t j : group) {
        if (in_region(hs[j].tsr, c.X_SE, kInRegionTol, kInRegionTol))
          hs[j].best.push_back({c.X_SE, c.quality, point_of[static_cast<std::size_t>(c.point)]});
      }
    }
  }
}

}  // namespace

HypothesisGenerator::HypothesisGenerator(RuleSet rules, const robot::RobotDescription& robot,
                                         std::shared_ptr<const reachability::MapStore> maps,
                                         HypothesisOptions options)
    : rules_(std::move(rules)), maps_(std::move(maps)), options_(options) {
  for (const auto& e : robot.end_effectors) {
    eefs_.emplace_back(e.name, e.kind == robot::EndEffector::Kind::hand ? "hand" : "foot");
  }
  for (const auto& r : rules_.rules) {
    for (const auto& want : r.end_effectors) {
      const bool known = std::any_of(eefs_.begin(), eefs_.end(), [&](const auto& e) {
        return e.first == want || e.second == want;
      });
      if (!known) {
        throw RulesError(
            fmt::format("{}: end effector '{}' is neither a kind (hand, foot) nor an end effector "
                        "of robot '{}'",
                        r.source, want, robot.robot_name));
      }
    }
  }
  if (!(options_.surface_resolution_m > 0))
    throw std::invalid_argument("surface_resolution_m must be > 0");
}

std::vector<Hypothesis> HypothesisGenerator::generate(const std::vector<Primitive>& primitives,
                                                      const Eigen::Isometry3d& X_SC) const {
  std::vector<Hypothesis> out;
  for (const auto& p : primitives) {
    const std::size_t first = out.size();
    std::vector<std::vector<PoseCandidate>> candidates;  // per hypothesis of this primitive
    std::vector<Eigen::Vector3d>
        points;  // in the stance frame, made on the first rule needing them
    bool sampled = false;
    for (const auto& rule : rules_.rules) {
      if (!rules_.matches(rule, p)) continue;
      const bool ring = wraps(p, rule);
      if (!ring && !sampled) {
        for (const auto& q :
             surface_points(p, options_.surface_resolution_m, options_.max_points_per_primitive))
          points.push_back(X_SC * q);
        sampled = true;
      }
      const Eigen::Vector3d dir_S =
          X_SC.linear() * (rule.along == Rule::Along::normal ? p.normal_S : p.axis_S);
      for (const auto& [name, kind] : eefs_) {
        if (std::find_if(rule.end_effectors.begin(), rule.end_effectors.end(),
                         [&](const std::string& w) { return w == name || w == kind; }) ==
            rule.end_effectors.end()) {
          continue;
        }
        Hypothesis h;
        h.id = static_cast<int>(out.size());
        h.primitive = p.id;
        h.affordance = rule.affordance;
        h.end_effector = name;
        h.rule = rule.source;
        h.surface_points = static_cast<int>(points.size());
        h.tsr = make_tsr(p, rule, X_SC);
        if (p.type == PrimitiveType::plane) h.outline_W = p.hull_P;  // W is P (make_tsr)
        auto& c = candidates.emplace_back();
        const EefMaps maps = maps_ ? maps_of(*maps_, name) : EefMaps{};
        if (ring) {
          rate_ring(h, maps, options_, c);
        } else if (!points.empty()) {
          // A cylinder's axis has no sign: both directions are in Omega.
          std::vector<Eigen::Vector3d> dirs = {dir_S};
          if (rule.along == Rule::Along::axis) dirs.push_back(-dir_S);
          rate_points(h, maps, points, dirs, rule.eef_axis, c);
        }
        h.maps = !maps_ ? std::string("no maps loaded") : describe(maps, name);
        h.reachable = h.best_stability > options_.sigma;
        out.push_back(std::move(h));
      }
    }
    if (maps_) select_poses(out, first, candidates, *maps_, options_);
  }
  return out;
}

}  // namespace afford::affordances
