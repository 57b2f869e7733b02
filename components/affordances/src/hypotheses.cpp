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
    // Along the axis (the hand's TCP on the axis), wrapped around it.
    t.bounds.row(2) << -0.5 * p.length_m, 0.5 * p.length_m;
  }
  return t;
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
    std::vector<Eigen::Vector3d> points;  // in the stance frame, made on the first matching rule
    bool sampled = false;
    for (const auto& rule : rules_.rules) {
      if (!rules_.matches(rule, p)) continue;
      if (!sampled) {
        for (const auto& q :
             surface_points(p, options_.surface_resolution_m, options_.max_points_per_primitive)) {
          points.push_back(X_SC * q);
        }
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
        if (!maps_) {
          h.maps = "no maps loaded";
        } else if (!points.empty()) {
          // A cylinder's axis has no sign: both directions are in Omega.
          std::vector<Eigen::Vector3d> dirs = {dir_S};
          if (rule.along == Rule::Along::axis) dirs.push_back(-dir_S);
          std::string stability_from, poses_from;
          for (const auto& d : dirs) {
            reachability::BatchQuery q;
            q.end_effector = name;
            q.points_S = points;
            q.alignment = {rule.eef_axis, d};
            // The poses from the best map loaded (fused M*S first, Sec. 3.3); Eq. 5 from the
            // stability map, which is the same query when no fused map is loaded.
            bool have_stability = false;
            try {
              q.kind = "";
              q.best_k = options_.best_k;
              const auto b = maps_->query(q);
              poses_from = reachability::to_string(b.kind);
              h.best.insert(h.best.end(), b.best.begin(), b.best.end());
              if (b.kind == reachability::QualityKind::stability) {
                for (double v : b.qualities) h.best_stability = std::max(h.best_stability, v);
                have_stability = true;
              }
            } catch (const std::invalid_argument&) {
              // no map of this end effector
            }
            if (!have_stability) {
              try {
                q.kind = "stability";
                q.best_k = 0;
                for (double v : maps_->query(q).qualities)
                  h.best_stability = std::max(h.best_stability, v);
                have_stability = true;
              } catch (const std::invalid_argument&) {
                // no stability map: H_R cannot include it
              }
            }
            if (have_stability) stability_from = "stability";
          }
          std::stable_sort(h.best.begin(), h.best.end(),
                           [](const auto& a, const auto& b) { return a.quality > b.quality; });
          if (static_cast<int>(h.best.size()) > options_.best_k) h.best.resize(options_.best_k);
          h.maps = stability_from.empty() && poses_from.empty()
                       ? fmt::format("no map of '{}'", name)
                       : fmt::format("Eq. 5: {}; poses: {}",
                                     stability_from.empty() ? "no stability map" : "stability map",
                                     poses_from.empty() ? "none" : poses_from + " map");
        }
        h.reachable = h.best_stability > options_.sigma;
        out.push_back(std::move(h));
      }
    }
  }
  return out;
}

}  // namespace afford::affordances
