#include <afford/affordances/messages.hpp>

#include <cmath>
#include <stdexcept>

#include <afford/msg/eigen_conversions.hpp>

namespace afford::affordances {

msg::TaskSpaceRegion to_msg(const Tsr& tsr) {
  msg::TaskSpaceRegion m;
  m.X_SW(msg::to_msg(tsr.X_SW));
  m.T_we(msg::to_msg(tsr.T_we));
  for (int i = 0; i < 6; ++i) {
    m.bounds()[2 * i] = tsr.bounds(i, 0);
    m.bounds()[2 * i + 1] = tsr.bounds(i, 1);
  }
  return m;
}

Tsr from_msg(const msg::TaskSpaceRegion& m) {
  Tsr t;
  t.X_SW = msg::from_msg(m.X_SW());
  t.T_we = msg::from_msg(m.T_we());
  for (int i = 0; i < 6; ++i) {
    t.bounds(i, 0) = m.bounds()[2 * i];
    t.bounds(i, 1) = m.bounds()[2 * i + 1];
    if (!(t.bounds(i, 0) <= t.bounds(i, 1)))
      throw std::invalid_argument("TSR bounds: min > max or NaN");
  }
  return t;
}

Hypothesis from_msg(const msg::AffordanceHypothesis& m) {
  Hypothesis h;
  h.id = static_cast<int>(m.id());
  h.primitive = static_cast<int>(m.primitive_id());
  h.affordance = m.affordance();
  h.end_effector = m.end_effector();
  h.rule = m.rule();
  h.surface_points = static_cast<int>(m.surface_points());
  h.best_stability = m.best_stability();
  h.reachable = m.reachable();
  h.maps = m.maps();
  h.verification = m.verification();
  for (size_t i = 0; i < m.best_poses().size(); ++i)
    h.best.push_back({msg::from_msg(m.best_poses()[i]),
                      i < m.best_qualities().size() ? m.best_qualities()[i] : 0.0, -1});
  h.tsr = from_msg(m.tsr());
  for (const auto& q : m.outline()) {
    if (!std::isfinite(q.x()) || !std::isfinite(q.y()))
      throw std::invalid_argument("hypothesis outline: a point is NaN or infinite");
    h.outline_W.emplace_back(q.x(), q.y());
  }
  return h;
}

msg::AffordanceHypothesis to_msg(const Hypothesis& h) {
  msg::AffordanceHypothesis m;
  m.id(static_cast<uint32_t>(h.id));
  m.primitive_id(static_cast<uint32_t>(h.primitive));
  m.affordance(h.affordance);
  m.end_effector(h.end_effector);
  m.rule(h.rule);
  m.surface_points(static_cast<uint32_t>(h.surface_points));
  m.best_stability(h.best_stability);
  m.reachable(h.reachable);
  m.maps(h.maps);
  m.verification(h.verification);
  for (const auto& b : h.best) {
    m.best_poses().push_back(msg::to_msg(b.X_SE));
    m.best_qualities().push_back(b.quality);
  }
  m.tsr(to_msg(h.tsr));
  for (const auto& q : h.outline_W) {
    msg::Point2 p;
    p.x(q.x());
    p.y(q.y());
    m.outline().push_back(p);
  }
  return m;
}

msg::AffordanceHypotheses to_msg(const std::vector<Hypothesis>& hs, const msg::Header& source,
                                 const Eigen::Isometry3d& X_SC, double processing_ms) {
  msg::AffordanceHypotheses out;
  out.header(source);
  out.stance_frame("stance");
  out.X_SC(msg::to_msg(X_SC));
  out.processing_ms(processing_ms);
  uint32_t reachable = 0;
  for (const auto& h : hs) {
    reachable += h.reachable ? 1 : 0;
    out.hypotheses().push_back(to_msg(h));
  }
  out.reachable_count(reachable);
  return out;
}

}  // namespace afford::affordances
