#include <afford/memory/messages.hpp>

#include <cmath>
#include <stdexcept>

#include <afford/affordances/messages.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/time.hpp>
#include <afford/perception/messages.hpp>
#include <afford/perception/outline.hpp>

namespace afford::memory {

namespace {

int64_t seconds_to_ns(double s) {
  return static_cast<int64_t>(std::llround(s * 1e9));
}

msg::Time time_msg(double s) {
  msg::Time t;
  msg::set_time(t, seconds_to_ns(s));
  return t;
}

}  // namespace

Frame frame_from_msgs(const msg::Primitives& primitives,
                      const msg::AffordanceHypotheses* hypotheses) {
  Frame f;
  f.stamp_s = msg::to_ns(primitives.header().stamp()) * 1e-9;
  try {
    const auto pose = perception::robot_pose_from_msg(primitives);
    if (!pose)
      throw std::invalid_argument(
          "the primitives carry no robot pose (has_robot_pose false): the memory is in the world "
          "and needs where the sensor was");
    f.X_WS = pose->X_WS;
    f.X_SC = pose->X_SC;
    f.primitives_C = perception::from_msg(primitives);
    if (hypotheses)
      for (const auto& h : hypotheses->hypotheses())
        f.hypotheses_S.push_back(affordances::from_msg(h));
  } catch (const perception::InputError& e) {
    throw std::invalid_argument(e.what());
  }
  return f;
}

VerificationRecord record_from_msg(const msg::VerificationResult& m) {
  VerificationRecord r;
  r.hypothesis_id = m.hypothesis_id();
  r.decision =
      m.decision() == "aborted" ? Verification::unverified : verification_from_string(m.decision());
  r.reason = m.reason();
  r.peak_force_n = m.peak_force_n();
  r.displacement_m = m.displacement_m();
  r.stamp_s = msg::to_ns(m.header().stamp()) * 1e-9;
  if (m.contact_force_n() > 0) r.p_W_contact = msg::from_msg(m.p_W_contact());
  return r;
}

msg::MemoryPrimitive to_msg(const PrimitiveEntry& e) {
  msg::MemoryPrimitive m;
  m.id(e.id);
  m.primitive(perception::to_msg(e.p_W));
  m.observations(static_cast<uint32_t>(e.observations));
  m.misses(static_cast<uint32_t>(e.misses));
  m.first_seen(time_msg(e.first_seen_s));
  m.last_seen(time_msg(e.last_seen_s));
  return m;
}

msg::MemoryHypothesis to_msg(const HypothesisEntry& e) {
  msg::MemoryHypothesis m;
  m.id(e.id);
  m.primitive_id(e.primitive_id);
  auto h = e.h_S;
  h.verification = to_string(e.state);
  m.hypothesis(affordances::to_msg(h));
  m.X_WS(msg::to_msg(e.X_WS));
  m.observations(static_cast<uint32_t>(e.observations));
  m.first_seen(time_msg(e.first_seen_s));
  m.last_seen(time_msg(e.last_seen_s));
  m.verification(to_string(e.state));
  m.tries(static_cast<uint32_t>(e.tries));
  if (e.last) {
    m.last_decision(e.last->decision == Verification::unverified ? "aborted"
                                                                 : to_string(e.last->decision));
    m.last_reason(e.last->reason);
    m.last_peak_force_n(e.last->peak_force_n);
    m.last_displacement_m(e.last->displacement_m);
    m.last_tried(time_msg(e.last->stamp_s));
  }
  return m;
}

msg::Primitives surfaces_msg(const AffordanceMemory& mem, const msg::Primitives& frame,
                             const Frame& f) {
  msg::Primitives out;
  out.header(frame.header());
  out.up(frame.up());
  out.has_robot_pose(true);
  out.X_WS(msg::to_msg(f.X_WS));
  out.X_SC(msg::to_msg(f.X_SC));
  const Eigen::Isometry3d X_CW = (f.X_WS * f.X_SC).inverse();
  for (const auto& e : mem.primitives())
    out.primitives().push_back(perception::to_msg(perception::expressed_in(e.p_W, X_CW)));
  return out;
}

msg::Belief belief_msg(const AffordanceMemory& mem, int64_t last_stamp_ns, uint64_t results,
                       double update_ms) {
  msg::Belief b;
  msg::stamp(b.header(), mem.updates() + results, last_stamp_ns);
  b.header().frame_id("world");
  b.frames(mem.updates());
  b.results(results);
  b.update_ms(update_ms);
  for (const auto& e : mem.primitives()) b.primitives().push_back(to_msg(e));
  for (const auto& e : mem.hypotheses()) b.hypotheses().push_back(to_msg(e));
  return b;
}

Query query_from_msg(const msg::MemoryQueryRequest& m) {
  Query q;
  q.affordance = m.affordance();
  q.end_effector = m.end_effector();
  if (m.reachable() == "true")
    q.reachable = true;
  else if (m.reachable() == "false")
    q.reachable = false;
  else if (!m.reachable().empty())
    throw std::invalid_argument("query: reachable '" + m.reachable() +
                                "': expected 'true', 'false' or empty");
  if (!m.verification().empty()) q.state = verification_from_string(m.verification());
  return q;
}

}  // namespace afford::memory
