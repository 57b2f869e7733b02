#include <afford/verification/verifier.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include <afford/core/geometry.hpp>

namespace afford::verification {
namespace {

namespace sc = statechart;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

double number(const sc::Send& s, const std::string& name) {
  const auto it = s.params.find(name);
  if (it == s.params.end() || !std::holds_alternative<double>(it->second))
    throw std::invalid_argument(fmt::format("the chart's '{}' has no number '{}'", s.event, name));
  return std::get<double>(it->second);
}

std::string text(const sc::Send& s, const std::string& name) {
  const auto it = s.params.find(name);
  return it == s.params.end() ? std::string() : sc::to_string(it->second);
}

}  // namespace

Candidate candidate_of(const affordances::Hypothesis& h) {
  Candidate c{h.id, h.affordance, h.end_effector, h.tsr, {}, h.outline_W, {}};
  for (const auto& b : h.best) c.pose_hints.push_back(b.X_SE);
  return c;
}

std::vector<ForceSample> resample(const std::vector<ForceSample>& profile, size_t n) {
  if (profile.size() <= n || n < 2) return profile;
  std::vector<ForceSample> out;
  const double t0 = profile.front().t_s, t1 = profile.back().t_s;
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(n - 1);
    while (k + 1 < profile.size() && profile[k + 1].t_s <= t) ++k;
    out.push_back(profile[k]);
  }
  // The peak must survive the resampling: it decided the try.
  const auto peak =
      std::max_element(profile.begin(), profile.end(),
                       [](const auto& a, const auto& b) { return a.force_n < b.force_n; });
  auto nearest = std::min_element(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.t_s - peak->t_s) < std::abs(b.t_s - peak->t_s);
  });
  *nearest = *peak;
  return out;
}

Verifier::Verifier(std::shared_ptr<const sc::Statechart> chart, Params params, Actions actions,
                   sc::Session::Hooks hooks)
    : params_(params), actions_(std::move(actions)), session_(std::move(chart), [&] {
        hooks.send = [this](const sc::Send& s) { return on_send(s); };
        return hooks;
      }()) {
  if (!actions_.plan || !actions_.move_joints || !actions_.move_cartesian || !actions_.stop ||
      !actions_.report)
    throw std::invalid_argument(
        "verification: every action (plan, move_joints, move_cartesian, stop, report) is needed");
}

void Verifier::start(Clock::time_point now) {
  now_ = now;
  session_.start(now);
  started_ = true;
  flush();
}

void Verifier::enqueue(std::vector<Candidate> candidates) {
  queue_.insert(queue_.end(), std::make_move_iterator(candidates.begin()),
                std::make_move_iterator(candidates.end()));
}

void Verifier::submit(sc::Event e) {
  pending_.push_back(std::move(e));
}

void Verifier::flush() {
  if (in_session_) return;  // the outer call flushes
  in_session_ = true;
  while (!pending_.empty()) {
    auto e = std::move(pending_.front());
    pending_.pop_front();
    session_.submit(std::move(e), now_);
  }
  in_session_ = false;
}

const Eigen::Isometry3d* Verifier::tcp() const {
  if (!robot_ || !current_) return nullptr;
  const auto it = robot_->X_WE.find(current_->candidate.end_effector);
  return it == robot_->X_WE.end() ? nullptr : &it->second;
}

double Verifier::travel() const {
  const auto* X = tcp();
  if (!X || !current_ || !current_->p_W_pre) return 0;
  return (X->translation() - *current_->p_W_pre).dot(current_->d_W);
}

bool along_axis(const affordances::Tsr& tsr) {
  const auto& b = tsr.bounds;
  return b(0, 0) == b(0, 1) && b(1, 0) == b(1, 1) && b(2, 0) < b(2, 1);
}

namespace {

// The bounds [lo, hi] of one axis kept margin_m inside, or their middle where they are narrower.
void keep_margin(affordances::Tsr& tsr, int axis, double margin_m) {
  auto lo = tsr.bounds(axis, 0), hi = tsr.bounds(axis, 1);
  if (hi - lo > 2 * margin_m) {
    lo += margin_m;
    hi -= margin_m;
  } else {
    lo = hi = 0.5 * (lo + hi);
  }
  tsr.bounds(axis, 0) = lo;
  tsr.bounds(axis, 1) = hi;
}

// A plane's pre-contact region: the TSR moved offset_m along the normal towards the hand, margin_m
// inside the extent box, at the point under p_S_at (inside the outline) where one is given.
ik::Target plane_pre_contact(const Candidate& c, double offset_m, double margin_m,
                             const Eigen::Vector3d& p_S_hand, Eigen::Vector3d* n_S,
                             const Eigen::Vector3d* p_S_at) {
  ik::Target t;
  t.tsr = c.tsr;
  Eigen::Vector3d n = c.tsr.X_SW.linear().col(2);
  // Perception orients normals towards the camera, but a hand below a table or a TSR from
  // elsewhere may see the other side: the normal that matters points towards the hand.
  if (n.dot(p_S_hand - c.tsr.X_SW.translation()) < 0) n = -n;
  const Eigen::Translation3d off(n * offset_m);
  t.tsr.X_SW = off * c.tsr.X_SW;
  for (int axis = 0; axis < 2; ++axis) keep_margin(t.tsr, axis, margin_m);
  if (p_S_at) {  // the region's point under p_S_at, a single position
    Eigen::Vector3d p_W = c.tsr.X_SW.inverse() * *p_S_at;
    // The outline is the surface seen; the extent box around it may reach past the surface's
    // edge (a wing seen in perspective, cut by the image border). Inside the outline by the
    // margin is inside the box by as much, as the box encloses it.
    if (c.outline_W.size() >= 3) p_W.head<2>() = keep_inside(c.outline_W, p_W.head<2>(), margin_m);
    for (int axis = 0; axis < 3; ++axis) {
      const double x = std::clamp(p_W[axis], t.tsr.bounds(axis, 0), t.tsr.bounds(axis, 1));
      t.tsr.bounds(axis, 0) = t.tsr.bounds(axis, 1) = x;
    }
  }
  for (const auto& X : c.pose_hints) t.pose_hints.push_back(off * X);
  *n_S = n;
  return t;
}

// Bars more upright than this are pushed where the push point is, not from above: 45 deg, half
// way between a rail (31 deg of stair pitch) and a post.
constexpr double kUprightBarCos = 0.7071;

// A cylinder's pre-contact pose (the region along the axis, a hand wrapped around it): one pose of
// the region, margin_m inside its ends at the height of p_S_at (else of the hand) along the axis,
// offset_m along its palm normal. A hold is loaded as the robot would load it: the palm pressing
// on the bar from above (the weight of the robot hangs on it); an upright bar (a post) is pushed
// from where p_S_at lies about its axis.
ik::Target axial_pre_contact(const Candidate& c, double offset_m, double margin_m,
                             const Eigen::Vector3d& p_S_hand, Eigen::Vector3d* n_S,
                             const Eigen::Vector3d* p_S_at) {
  ik::Target t;
  t.tsr = c.tsr;
  keep_margin(t.tsr, 2, margin_m);
  const Eigen::Vector3d p_W = c.tsr.X_SW.inverse() * (p_S_at ? *p_S_at : p_S_hand);
  const double z = std::clamp(p_W.z(), t.tsr.bounds(2, 0), t.tsr.bounds(2, 1));
  // The direction about the axis to push from (in W's xy plane): upwards, unless the bar is
  // upright; the push point's then (the hand's, on the axis).
  const Eigen::Vector3d up_W = c.tsr.X_SW.linear().transpose() * Eigen::Vector3d::UnitZ();
  Eigen::Vector2d from = std::abs(up_W.z()) < kUprightBarCos ? up_W.head<2>() : p_W.head<2>();
  if (from.norm() < 1e-9) from = (c.tsr.X_SW.inverse() * p_S_hand).head<2>();
  // The palm at yaw 0 (T_we: on the ring, z out of the surface): turned until it faces `from`.
  const Eigen::Vector3d r0 = c.tsr.T_we.translation().norm() > 1e-9
                                 ? Eigen::Vector3d(c.tsr.T_we.translation())
                                 : Eigen::Vector3d(c.tsr.T_we.linear().col(2));
  const double yaw = r0.head<2>().norm() > 1e-9 && from.norm() > 1e-9
                         ? std::atan2(from.y(), from.x()) - std::atan2(r0.y(), r0.x())
                         : 0.0;
  const Eigen::Isometry3d X_SW_at =
      c.tsr.X_SW * Eigen::Translation3d(0, 0, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d n = (X_SW_at * c.tsr.T_we).linear().col(2);  // out of the surface
  const Eigen::Translation3d off(n * offset_m);
  t.tsr.X_SW = off * X_SW_at;
  t.tsr.bounds.setZero();  // that one pose
  t.pose_hints = {off * X_SW_at * c.tsr.T_we};
  *n_S = n;
  return t;
}

}  // namespace

ik::Target Verifier::pre_contact_target(const Candidate& c, double offset_m,
                                        const Eigen::Vector3d& p_S_hand, Eigen::Vector3d* n_S,
                                        const Eigen::Vector3d* p_S_at) const {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  ik::Target t = along_axis(c.tsr)
                     ? axial_pre_contact(c, offset_m, params_.edge_margin_m, p_S_hand, &n, p_S_at)
                     : plane_pre_contact(c, offset_m, params_.edge_margin_m, p_S_hand, &n, p_S_at);
  t.end_effector = c.end_effector;
  t.name = fmt::format("h{} {} pre-contact", c.id, c.affordance);
  // Off the surface (offset_m): the pose touches nothing, so the IK grants the hand no contact with
  // the surface (Target::primitive): on the way to a bar it grazed the bar within that tolerance.
  t.primitive = -1;
  if (n_S) *n_S = n;
  return t;
}

Eigen::Vector3d touch_point(const ik::Target& target, const Eigen::Vector3d& n_S, double offset_m) {
  const auto& b = target.tsr.bounds;
  const Eigen::Isometry3d X_SE = target.tsr.X_SW * Eigen::Translation3d(b(0, 0), b(1, 0), b(2, 0)) *
                                 Eigen::AngleAxisd(b(5, 0), Eigen::Vector3d::UnitZ()) *
                                 target.tsr.T_we;
  return X_SE.translation() - n_S * offset_m;
}

Eigen::Vector2d keep_inside(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& p,
                            double margin_m) {
  if (outline.size() < 3) return p;
  // The area centroid (the vertices' mean leans towards where the hull has many short edges).
  double area2 = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < outline.size(); ++i) {
    const auto& a = outline[i];
    const auto& b = outline[(i + 1) % outline.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    area2 += cross;
    centroid += cross * (a + b);
  }
  if (std::abs(area2) < 1e-12) return p;
  centroid /= 3.0 * area2;
  // Along p -> centroid, each edge's distance grows linearly: the least step that makes every
  // edge margin_m away (counter-clockwise: the inside is left of each edge).
  const Eigen::Vector2d to_c = centroid - p;
  double t = 0;
  for (size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d e = outline[(i + 1) % outline.size()] - outline[i];
    if (e.norm() < 1e-12) continue;
    const Eigen::Vector2d inward = Eigen::Vector2d(-e.y(), e.x()).normalized();
    const double d = inward.dot(p - outline[i]);
    if (d >= margin_m) continue;
    const double gain = inward.dot(to_c);
    t = std::max(t, gain > 1e-12 ? (margin_m - d) / gain : 1.0);
  }
  return p + std::min(t, 1.0) * to_c;
}

std::vector<Eigen::Vector3d> push_points(const Candidate& c, const Eigen::Vector3d& p_S_hand) {
  if (c.pose_hints.empty()) return {p_S_hand};
  const auto nearest_hand_first = [&](std::vector<Eigen::Vector3d>& points) {
    std::stable_sort(points.begin(), points.end(), [&](const auto& a, const auto& b) {
      return (a - p_S_hand).norm() < (b - p_S_hand).norm();
    });
  };
  if (along_axis(c.tsr)) {
    // A bar (a handrail) is held where it is nearest: the plan that follows grasps it there (a
    // press at the far end of what the head saw left Fig. 10's step and grasp at the edge of
    // reach).
    std::vector<Eigen::Vector3d> points;
    for (const auto& X : c.pose_hints) points.push_back(X.translation());
    nearest_hand_first(points);
    return points;
  }
  // The medoid of the best poses (Sec. 3.3): the maps' best pose alone often lies on an edge of
  // the surface (nearest the robot), where a palm would slip off or touch what is beside it; the
  // medoid is a pose of the k best in the middle of the others.
  size_t best = 0;
  double best_sum = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < c.pose_hints.size(); ++i) {
    double sum = 0;
    for (const auto& X : c.pose_hints)
      sum += (X.translation() - c.pose_hints[i].translation()).norm();
    if (sum < best_sum - 1e-12) {
      best_sum = sum;
      best = i;
    }
  }
  std::vector<Eigen::Vector3d> rest;
  for (size_t i = 0; i < c.pose_hints.size(); ++i)
    if (i != best) rest.push_back(c.pose_hints[i].translation());
  nearest_hand_first(rest);
  rest.insert(rest.begin(), c.pose_hints[best].translation());
  return rest;
}

bool Verifier::on_send(const sc::Send& s) {
  if (!current_) return false;
  auto& c = *current_;
  try {
    if (s.event == "ik.plan") {
      const auto* X = tcp();
      if (!X)
        throw std::invalid_argument(
            fmt::format("no state of end effector '{}' yet", c.candidate.end_effector));
      const Eigen::Vector3d p_S_hand = robot_->X_WS.inverse() * X->translation();
      c.offset_m = number(s, "offset");
      c.p_S_hand = p_S_hand;
      c.push_points = push_points(c.candidate, p_S_hand);
      c.p_S_surface = c.push_points.front();
      c.plan_attempt = 0;
      request_via();
    } else if (s.event == "robot.move_pre") {
      if (c.joints.empty()) throw std::invalid_argument("robot.move_pre before a plan");
      c.mode = Mode::joints;
      c.q_start = joints_now(c.joints);
      const auto path = joint_path();  // start, via, steps, pre-contact
      std::vector<double> times;
      double t = 0;
      for (size_t i = 1; i < path.size(); ++i)
        times.push_back(t += joint_time(path[i - 1], path[i]));
      actions_.move_joints(c.joints, {path.begin() + 1, path.end()}, times);
    } else if (s.event == "robot.approach") {
      c.mode = Mode::approach;
      c.approach_speed = number(s, "speed");
      c.approach_distance = number(s, "distance");
      command(now_);
    } else if (s.event == "robot.push") {
      c.mode = Mode::push;
      c.push_rate = number(s, "rate");
      c.f_push_start = force_n_;
      c.push_started = now_;
      c.contact_force_n = force_n_;
      if (const auto* X = tcp()) c.p_W_contact = X->translation();
      command(now_);
    } else if (s.event == "robot.hold") {
      c.mode = Mode::hold;
      command(now_);
    } else if (s.event == "robot.retract") {
      c.mode = Mode::retract;
      actions_.stop();  // a joint motion under way ends here
      command(now_);
    } else if (s.event == "result") {
      finish(s);
    } else {
      return false;
    }
  } catch (const std::exception& e) {
    // The chart sees error.communication; the reason is logged by the host via the chart's hooks.
    last_error_ = e.what();
    return false;
  }
  return true;
}

void Verifier::request_via() {
  auto& c = *current_;
  c.q_via.resize(0);
  c.q_steps.clear();
  // First the via pose, then the pre-contact pose on the same point.
  request_plan(pre_contact_target(c.candidate, c.offset_m + params_.via_offset_m, c.p_S_hand,
                                  &c.n_S, &c.p_S_surface),
               robot_->q);
}

void Verifier::request_step(const Eigen::VectorXd& q_prev) {
  auto& c = *current_;
  const int steps = std::max(1, params_.approach_steps);
  const int k = static_cast<int>(c.q_steps.size()) + 1;  // 1 .. steps; the last: pre-contact
  const double offset_m =
      c.offset_m + params_.via_offset_m * (1.0 - static_cast<double>(k) / steps);
  const auto target = pre_contact_target(c.candidate, offset_m, c.p_S_hand, &c.n_S, &c.p_S_surface);
  if (k == steps) c.p_S_target = touch_point(target, c.n_S, c.offset_m);
  request_plan(target, q_prev);
}

std::vector<Eigen::VectorXd> Verifier::joint_path() const {
  const auto& c = *current_;
  std::vector<Eigen::VectorXd> path;
  for (const auto* q : {&c.q_start, &c.q_via})
    if (q->size() > 0) path.push_back(*q);
  path.insert(path.end(), c.q_steps.begin(), c.q_steps.end());
  if (c.q_pre.size() > 0) path.push_back(c.q_pre);
  return path;
}

void Verifier::retract_along_path(const Eigen::VectorXd& q_now) {
  const auto path = joint_path();
  // The segment nearest q_now: back through its first point and every one before it.
  size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const double d = afford::segment_distance(q_now, path[i], path[i + 1]);
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  std::vector<Eigen::VectorXd> points;
  std::vector<double> times;
  Eigen::VectorXd from = q_now;
  double t = 0;
  for (size_t i = nearest + 1; i-- > 0;) {
    points.push_back(path[i]);
    times.push_back(t += joint_time(from, path[i]));
    from = path[i];
  }
  actions_.move_joints(current_->joints, points, times);
}

void Verifier::request_plan(const ik::Target& target, const Eigen::VectorXd& initial) {
  ik::Request r;
  r.targets.push_back(target);
  r.time_budget_s = params_.ik_time_budget_s;
  r.initial = initial;
  r.seed = 1 + static_cast<uint64_t>(current_->plan_attempt);
  // The motion there is a joint-space line from `initial` (the robot's configuration, then the
  // via pose's): the IK refuses one that sweeps through the scene or the robot itself.
  r.check_path = true;
  r.obstacles = current_->candidate.obstacles;
  current_->plan_token = next_token_++;
  actions_.plan(current_->plan_token, r);
}

Eigen::VectorXd Verifier::joints_now(const std::vector<std::string>& joints) const {
  Eigen::VectorXd q(static_cast<long>(joints.size()));
  for (size_t k = 0; k < joints.size(); ++k) {
    const auto it = std::find(robot_->joint_names.begin(), robot_->joint_names.end(), joints[k]);
    if (it == robot_->joint_names.end())
      throw std::invalid_argument(fmt::format("the robot state has no joint '{}'", joints[k]));
    q[static_cast<long>(k)] = robot_->q[it - robot_->joint_names.begin()];
  }
  return q;
}

double Verifier::joint_time(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const {
  // A time the robot can keep (at least one robot cycle, so that points' times increase).
  constexpr double kMinSegment_s = 0.01;
  return std::max(kMinSegment_s, (to - from).cwiseAbs().maxCoeff() / params_.joint_speed_radps);
}

void Verifier::command(Clock::time_point now) {
  if (!current_) return;
  auto& c = *current_;
  const auto& eef = c.candidate.end_effector;
  switch (c.mode) {
    case Mode::none:
    case Mode::joints:
      return;
    case Mode::hold:
      actions_.move_cartesian(eef, Eigen::Vector3d::Zero(), 0.0);
      c.mode = Mode::none;
      return;
    case Mode::approach:
      if (travel() >= c.approach_distance) {
        actions_.move_cartesian(eef, Eigen::Vector3d::Zero(), 0.0);
        c.mode = Mode::none;
        submit({"robot.arrived", {}});
        return;
      }
      actions_.move_cartesian(eef, c.d_W * c.approach_speed, params_.command_horizon_s);
      return;
    case Mode::push: {
      const double f_cmd = c.f_push_start + c.push_rate * seconds(now - c.push_started);
      const double v = std::clamp(params_.admittance_mps_per_n * (f_cmd - force_n_),
                                  -params_.push_speed_max_mps, params_.push_speed_max_mps);
      actions_.move_cartesian(eef, c.d_W * v, params_.command_horizon_s);
      return;
    }
    case Mode::retract_joints:
      return;  // on_robot reports the arrival where the try began
    case Mode::retract: {
      // Back to the pre-contact plane along the approach (or where the hand is, when it never got
      // past it), then by joints back along the checked path (the steps, the via pose) to where
      // the try's motion began; aborted during that motion, from where it is along the same path.
      if (!c.p_W_pre || travel() <= params_.retract_tolerance_m) {
        actions_.move_cartesian(eef, Eigen::Vector3d::Zero(), 0.0);
        const Eigen::VectorXd q_now = c.q_start.size() > 0 ? joints_now(c.joints) : c.q_start;
        if (c.q_start.size() > 0 &&
            (q_now - c.q_start).cwiseAbs().maxCoeff() > params_.arrive_tolerance_rad) {
          c.mode = Mode::retract_joints;
          retract_along_path(q_now);
          return;
        }
        c.mode = Mode::none;
        submit({"robot.arrived", {}});
        return;
      }
      actions_.move_cartesian(eef, -c.d_W * params_.retract_speed_mps, params_.command_horizon_s);
      return;
    }
  }
}

void Verifier::on_robot(const RobotView& state, Clock::time_point now) {
  now_ = now;
  robot_ = state;
  if (current_) {
    auto& c = *current_;
    const auto at = [&](const Eigen::VectorXd& goal) {
      double err = 0;
      for (size_t k = 0; k < c.joints.size(); ++k) {
        const auto it = std::find(state.joint_names.begin(), state.joint_names.end(), c.joints[k]);
        if (it != state.joint_names.end())
          err = std::max(
              err, std::abs(state.q[it - state.joint_names.begin()] - goal[static_cast<long>(k)]));
      }
      return err <= params_.arrive_tolerance_rad;
    };
    if (c.mode == Mode::joints && !state.moving && at(c.q_pre)) {
      c.mode = Mode::none;
      if (const auto* X = tcp()) {
        c.p_W_pre = X->translation();
        c.d_W = -(state.X_WS.linear() * c.n_S);
      }
      submit({"robot.arrived", {}});
    }
    if (c.mode == Mode::retract_joints && !state.moving && at(c.q_start)) {
      c.mode = Mode::none;
      submit({"robot.arrived", {}});
    }
    command(now);
  }
  flush();
}

std::vector<Verifier::InputState> Verifier::input_states(Clock::time_point now) const {
  std::vector<InputState> out;
  out.push_back({"robot state", robot_.has_value(), robot_ ? "received" : "none yet"});
  std::string wrench = "none yet";
  if (last_wrench_) {
    wrench = sensor_live(now) ? "live"
                              : fmt::format("last {:.1f} s ago (stale after {:.1f} s)",
                                            seconds(now - *last_wrench_), params_.wrench_timeout_s);
  }
  out.push_back({"wrench", sensor_live(now), wrench});
  out.push_back({"IK service", planner_available_, planner_available_ ? "a server" : "no server"});
  return out;
}

void Verifier::on_wrench(const Wrench& w_S, Clock::time_point now) {
  now_ = now;
  last_wrench_ = now;
  force_n_ = w_S.head<3>().norm();
  if (current_) {
    auto& c = *current_;
    const bool pushing = c.mode == Mode::push || session_.in("push");
    const double displacement =
        pushing && c.p_W_contact && tcp()
            ? std::max(0.0, (tcp()->translation() - *c.p_W_contact).dot(c.d_W))
            : 0.0;
    if (c.mode == Mode::approach || pushing)
      c.profile.push_back({seconds(now - c.started), force_n_, displacement});
    submit({"wrench",
            {{"force", force_n_},
             {"displacement", displacement},
             {"fx", w_S[0]},
             {"fy", w_S[1]},
             {"fz", w_S[2]},
             {"tx", w_S[3]},
             {"ty", w_S[4]},
             {"tz", w_S[5]}}});
  }
  flush();
}

void Verifier::on_sensor_stale(Clock::time_point now) {
  now_ = now;
  if (current_ && !current_->stale_sent && session_.in("trying")) {
    current_->stale_sent = true;
    last_error_ = fmt::format("hypothesis {}: the sensor's driver reports stale wrenches",
                              current_->candidate.id);
    submit({"wrench.stale", {}});
  }
  flush();
}

void Verifier::on_plan(uint64_t token, bool solved, const std::vector<std::string>& joints,
                       const Eigen::VectorXd& q, const std::string& message,
                       Clock::time_point now) {
  now_ = now;
  if (!current_ || token != current_->plan_token) return;  // an answer to an abandoned try
  auto& c = *current_;
  const bool ok = solved && joints.size() == static_cast<size_t>(q.size());
  if (ok && c.q_via.size() == 0) {
    // The via pose is solved: now the steps towards the pre-contact pose, each from the last.
    c.joints = joints;
    c.q_via = q;
    c.q_steps.clear();
    request_step(q);
    submit({"ik.progress", {{"step", std::string("via pose solved")}}});
  } else if (ok && static_cast<int>(c.q_steps.size()) + 1 < params_.approach_steps) {
    c.q_steps.push_back(q);
    request_step(q);
    submit({"ik.progress", {{"step", fmt::format("step {} solved", c.q_steps.size())}}});
  } else if (ok) {
    c.q_pre = q;
    submit({"ik.done", {}});
  } else if (c.plan_attempt + 1 < params_.ik_attempts) {
    // The whole plan again, on the IK's next random stream, at the next point to push.
    ++c.plan_attempt;
    c.p_S_surface = c.push_points[static_cast<size_t>(c.plan_attempt) % c.push_points.size()];
    request_via();
    submit({"ik.progress",
            {{"step", fmt::format("plan {} of {} at ({:.3f}, {:.3f}, {:.3f}) in the stance frame",
                                  c.plan_attempt + 1, params_.ik_attempts, c.p_S_surface.x(),
                                  c.p_S_surface.y(), c.p_S_surface.z())}}});
  } else {
    submit({"ik.failed", {{"message", message}}});
  }
  flush();
}

void Verifier::on_event(sc::Event e, Clock::time_point now) {
  now_ = now;
  submit(std::move(e));
  flush();
}

void Verifier::advance(Clock::time_point now) {
  now_ = now;
  if (!started_) return;
  if (current_ && session_.in("trying") && !current_->stale_sent && !sensor_live(now) &&
      seconds(now - current_->started) > params_.wrench_timeout_s) {
    current_->stale_sent = true;
    const double age = last_wrench_ ? seconds(now - *last_wrench_) : -1.0;
    last_error_ = fmt::format("hypothesis {}: no wrench for {:.3f} s (more than {} s)",
                              current_->candidate.id, age, params_.wrench_timeout_s);
    submit({"wrench.stale", {{"age_s", age}}});
  }
  session_.advance(now);
  flush();
  // A try starts only with a robot state and a live wrench: never push without a sensor.
  if (!current_ && !queue_.empty() && robot_ && session_.in("idle") && sensor_live(now) &&
      planner_available_) {
    current_.emplace();
    current_->candidate = std::move(queue_.front());
    queue_.erase(queue_.begin());
    current_->started = now;
    submit({"verify", {{"hypothesis", fmt::format("{}", current_->candidate.id)}}});
    flush();
  }
}

void Verifier::finish(const sc::Send& s) {
  auto& c = *current_;
  Result r;
  r.hypothesis_id = c.candidate.id;
  r.affordance = c.candidate.affordance;
  r.end_effector = c.candidate.end_effector;
  r.decision = text(s, "decision");
  r.reason = text(s, "reason");
  r.peak_force_n = number(s, "peak_n");
  r.displacement_m = number(s, "displacement_m");
  r.contact_force_n = c.contact_force_n;
  if (c.p_W_contact) r.p_W_contact = *c.p_W_contact;
  r.approach_W = c.d_W;
  if (c.p_S_target && robot_) r.p_W_target = robot_->X_WS * *c.p_S_target;
  r.duration_s = seconds(now_ - c.started);
  r.profile = resample(c.profile, params_.profile_points);
  current_.reset();
  actions_.report(r);
}

}  // namespace afford::verification
