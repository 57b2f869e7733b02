#include <afford/ik/ik.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <time.h>

#include <fmt/format.h>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <afford/core/random.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/stability.hpp>
#include <afford/robot/stance.hpp>

namespace afford::ik {

namespace {

// Now on a time budget's clock (s): this thread's CPU time, or the monotonic wall clock.
double budget_now_s(BudgetClock clock) {
  if (clock == BudgetClock::wall)
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// "name=value" onto Ipopt's option list: an integer, a number or a string option, whichever the
// name takes (Ipopt refuses the other kinds).
bool set_ipopt_option(Ipopt::OptionsList& list, const std::string& o) {
  const auto eq = o.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  const std::string name = o.substr(0, eq), value = o.substr(eq + 1);
  char* end = nullptr;
  const long i = std::strtol(value.c_str(), &end, 10);
  if (end && *end == '\0' && !value.empty() &&
      list.SetIntegerValue(name, static_cast<Ipopt::Index>(i)))
    return true;
  const double x = std::strtod(value.c_str(), &end);
  if (end && *end == '\0' && !value.empty() && list.SetNumericValue(name, x)) return true;
  return list.SetStringValue(name, value);
}

using robot::Jacobian3;
using robot::Jacobian6;
// A "flat on the surface" axis may not flip: z'.z >= cos 60 deg.
constexpr double kAlignedMinCos = 0.5;
// Iterations of the damped-least-squares seed.
constexpr int kSeedIterations = 100;

enum class RotationKind { fixed, free_about_z, free };

RotationKind rotation_kind(const affordances::Tsr& t) {
  const auto& b = t.bounds;
  const bool roll_pitch_zero = b(3, 0) == 0 && b(3, 1) == 0 && b(4, 0) == 0 && b(4, 1) == 0;
  const bool yaw_zero = b(5, 0) == 0 && b(5, 1) == 0;
  const bool yaw_free = b(5, 0) <= -std::numbers::pi && b(5, 1) >= std::numbers::pi;
  const bool all_free = yaw_free && b(3, 0) <= -std::numbers::pi && b(3, 1) >= std::numbers::pi &&
                        b(4, 0) <= -std::numbers::pi / 2 && b(4, 1) >= std::numbers::pi / 2;
  if (roll_pitch_zero && yaw_zero) return RotationKind::fixed;
  if (roll_pitch_zero && yaw_free) return RotationKind::free_about_z;
  if (all_free) return RotationKind::free;
  throw std::invalid_argument(
      "TSR rotation bounds must be fixed (all 0), free about z (roll = pitch = 0, yaw in [-pi, "
      "pi]) or free");
}

Eigen::Vector3d rotvec(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

struct TargetData {
  int link = -1;
  Eigen::Isometry3d X_LEp = Eigen::Isometry3d::Identity();  // E' = E * T_we^-1 in the link frame
  RotationKind rot = RotationKind::free;
  const Target* target = nullptr;
  // Contact points in the link frame, and the outline's edges in w's xy as (n_x, n_y, b): a point p
  // is inside by n . p - b (the inward normal n).
  std::vector<Eigen::Vector3d> contacts_L;
  std::vector<Eigen::Vector3d> edges_W;
  double margin = 0;
  int contact_rows() const { return static_cast<int>(contacts_L.size() * edges_W.size()); }
};

// The edges of a convex counter-clockwise outline as inward half-planes (degenerate edges
// dropped).
std::vector<Eigen::Vector3d> inward_edges(const std::vector<Eigen::Vector2d>& outline) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d a = outline[i], b = outline[(i + 1) % outline.size()];
    if ((b - a).norm() < 1e-9) continue;
    const Eigen::Vector2d d = (b - a).normalized();
    const Eigen::Vector2d n(-d.y(), d.x());
    out.emplace_back(n.x(), n.y(), n.dot(a));
  }
  return out;
}

// The smallest inward distance of a target's contact points to its outline's edges (m; negative
// outside), with the TCP's link at X_SL.
double contact_clearance(const TargetData& t, const Eigen::Isometry3d& X_SL) {
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& c : t.contacts_L) {
    const Eigen::Vector3d p_w = t.target->tsr.X_SW.inverse() * (X_SL * c);
    for (const auto& e : t.edges_W) worst = std::min(worst, e.head<2>().dot(p_w.head<2>()) - e.z());
  }
  return worst;
}

std::vector<TargetData> target_data(const robot::RobotDescription& description,
                                    const Request& req) {
  std::vector<TargetData> targets;
  for (const auto& t : req.targets) {
    const auto& eef =
        description.end_effector(t.end_effector);  // throws ModelError for an unknown one
    TargetData d;
    d.link = eef.link;
    d.X_LEp = eef.X_LE * t.tsr.T_we.inverse();
    d.rot = rotation_kind(t.tsr);
    d.target = &t;
    if (t.outline_W.size() >= 3) {
      for (const auto& c : eef.contacts_E) d.contacts_L.push_back(eef.X_LE * c);
      d.edges_W = inward_edges(t.outline_W);
      d.margin = req.contact_margin_m;
    }
    targets.push_back(std::move(d));
  }
  return targets;
}

// The nonlinear program for Ipopt. Constraint rows: right sole position (3) and orientation (3);
// per target: position in w (3) and orientation (fixed: 3; free about z: z' x, y, z); per polygon
// edge: the CoM's distance inside it.
class Problem : public Ipopt::TNLP {
 public:
  Problem(const robot::RobotModel& m, const robot::Root& root, int right_link,
          const Eigen::Isometry3d& right_X_LE, const Eigen::Isometry3d& X_SR, bool right_fixed,
          std::vector<TargetData> targets, const robot::SupportPolygon& polygon,
          const Eigen::VectorXd& q_rest, const Eigen::VectorXd& q0)
      : m_(m),
        root_(root),
        right_link_(right_link),
        right_X_LE_(right_X_LE),
        X_SR_(X_SR),
        right_fixed_(right_fixed),
        targets_(std::move(targets)),
        polygon_(polygon),
        q_ref_(q_rest),
        q0_(q0),
        data_(m),
        best_(q0) {
    n_ = m.dof();
    rows_ = count_rows(right_fixed_, targets_, polygon_);
    J6_.resize(6, n_);
  }

  /// Constraint rows of a problem: the Jacobian is dense, so this and the joint count are its
  /// whole structure (what Ipopt's ReOptimizeTNLP needs to stay the same).
  static int count_rows(bool right_fixed, const std::vector<TargetData>& targets,
                        const robot::SupportPolygon& polygon) {
    int rows = right_fixed ? 6 : 0;
    for (const auto& t : targets)
      rows += 3 +
              (t.rot == RotationKind::fixed          ? 3
               : t.rot == RotationKind::free_about_z ? 3
                                                     : 0) +
              t.contact_rows();
    return rows + static_cast<int>(polygon.vertices.size());
  }
  int rows() const { return rows_; }

  /// The same structure with other targets, polygon and seed (a reused workspace).
  void reset(std::vector<TargetData> targets, const robot::SupportPolygon& polygon,
             const Eigen::VectorXd& q0) {
    targets_ = std::move(targets);
    polygon_ = polygon;
    if (count_rows(right_fixed_, targets_, polygon_) != rows_)
      throw std::logic_error("IK workspace reused for another problem structure");
    set_seed(q0);
  }
  void set_seed(const Eigen::VectorXd& q0) {
    q0_ = q0;
    best_ = q0;
    have_ = false;
  }
  /// The configuration the posture cost pulls towards.
  void set_reference(const Eigen::VectorXd& q_ref) { q_ref_ = q_ref; }
  /// End of this solve on the budget's clock (Ipopt's own max_cpu_time counts the process's CPU
  /// time, and across re-optimisations of one application).
  void set_deadline(BudgetClock clock, double end_s,
                    std::chrono::steady_clock::time_point wall_end) {
    clock_ = clock;
    deadline_s_ = end_s;
    wall_deadline_ = wall_end;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    // false: Ipopt stops (User_Requested_Stop)
    return budget_now_s(clock_) < deadline_s_ && std::chrono::steady_clock::now() < wall_deadline_;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = rows_;
    nnz_jac = n_ * rows_;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int j = 0; j < n_; ++j) {
      xl[j] = m_.limits()[j].lower;
      xu[j] = m_.limits()[j].upper;
    }
    int r = 0;
    for (; r < (right_fixed_ ? 6 : 0); ++r)
      gl[r] = gu[r] = 0.0;  // the right sole stays on its stance pose
    for (const auto& t : targets_) {
      for (int i = 0; i < 3; ++i, ++r) {
        gl[r] = t.target->tsr.bounds(i, 0);
        gu[r] = t.target->tsr.bounds(i, 1);
      }
      if (t.rot == RotationKind::fixed) {
        for (int i = 0; i < 3; ++i, ++r) gl[r] = gu[r] = 0.0;
      } else if (t.rot == RotationKind::free_about_z) {
        gl[r] = gu[r] = 0.0;
        ++r;
        gl[r] = gu[r] = 0.0;
        ++r;
        gl[r] = kAlignedMinCos;
        gu[r] = 1.0;
        ++r;
      }
      for (int k = 0; k < t.contact_rows(); ++k, ++r) {
        gl[r] = t.margin;
        gu[r] = 2e19;
      }
    }
    for (size_t e = 0; e < polygon_.vertices.size(); ++e, ++r) {
      gl[r] = 0.0;
      gu[r] = 2e19;  // Ipopt's "no upper bound"
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (int j = 0; j < n_; ++j)
      x[j] = std::clamp(q0_[j], m_.limits()[j].lower, m_.limits()[j].upper);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = 0;
    for (int j = 0; j < n_; ++j) f += 0.5 * (x[j] - q_ref_[j]) * (x[j] - q_ref_[j]);
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    for (int j = 0; j < n_; ++j) g[j] = x[j] - q_ref_[j];
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index,
              Ipopt::Number* g) override {
    update(x, new_x);
    int r = 0;
    if (right_fixed_) {
      const Eigen::Isometry3d X_R = robot::frame_pose(m_, data_, right_link_) * right_X_LE_;
      const Eigen::Vector3d dp = X_R.translation() - X_SR_.translation();
      const Eigen::Vector3d dw = rotvec(X_R.linear() * X_SR_.linear().transpose());
      for (int i = 0; i < 3; ++i) g[r++] = dp[i];
      for (int i = 0; i < 3; ++i) g[r++] = dw[i];
    }
    for (const auto& t : targets_) {
      const Eigen::Isometry3d X_SEp = robot::frame_pose(m_, data_, t.link) * t.X_LEp;
      const Eigen::Isometry3d& X_SW = t.target->tsr.X_SW;
      const Eigen::Vector3d p_w =
          X_SW.linear().transpose() * (X_SEp.translation() - X_SW.translation());
      for (int i = 0; i < 3; ++i) g[r++] = p_w[i];
      const Eigen::Matrix3d R_wE = X_SW.linear().transpose() * X_SEp.linear();
      if (t.rot == RotationKind::fixed) {
        const Eigen::Vector3d e = rotvec(R_wE);
        for (int i = 0; i < 3; ++i) g[r++] = e[i];
      } else if (t.rot == RotationKind::free_about_z) {
        const Eigen::Vector3d z = R_wE.col(2);
        for (int i = 0; i < 3; ++i) g[r++] = z[i];
      }
      if (t.contact_rows() == 0) continue;
      const Eigen::Isometry3d X_SL = robot::frame_pose(m_, data_, t.link);
      for (const auto& c : t.contacts_L) {
        const Eigen::Vector3d p_w = X_SW.inverse() * (X_SL * c);
        for (const auto& e : t.edges_W) g[r++] = e.head<2>().dot(p_w.head<2>()) - e.z();
      }
    }
    const Eigen::Vector3d c = robot::center_of_mass(m_, data_);
    for (size_t e = 0; e < polygon_.vertices.size(); ++e) g[r++] = edge_distance(e, c.head<2>());
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (!values) {
      for (int r = 0, k = 0; r < rows_; ++r) {
        for (int j = 0; j < n_; ++j, ++k) {
          iRow[k] = r;
          jCol[k] = j;
        }
      }
      return true;
    }
    update(x, new_x);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(values,
                                                                                         rows_, n_);
    int r = 0;
    if (right_fixed_) {
      robot::frame_jacobian(m_, data_, right_link_, J6_, right_X_LE_.translation());
      J.middleRows(r, 6) =
          J6_;  // position rows; the rotation-vector rows are the angular velocity near 0
      r += 6;
    }
    for (const auto& t : targets_) {
      robot::frame_jacobian(m_, data_, t.link, J6_, t.X_LEp.translation());
      const Eigen::Isometry3d X_SEp = robot::frame_pose(m_, data_, t.link) * t.X_LEp;
      const Eigen::Matrix3d R_WS = t.target->tsr.X_SW.linear().transpose();
      J.middleRows(r, 3) = R_WS * J6_.topRows(3);
      r += 3;
      if (t.rot == RotationKind::fixed) {
        J.middleRows(r, 3) = R_WS * J6_.bottomRows(3);
        r += 3;
      } else if (t.rot == RotationKind::free_about_z) {
        // d(R_SE' e_z)/dt = omega x (R_SE' e_z)
        J.middleRows(r, 3) = R_WS * (-skew(X_SEp.linear().col(2))) * J6_.bottomRows(3);
        r += 3;
      }
      for (const auto& c : t.contacts_L) {
        robot::frame_jacobian(m_, data_, t.link, J6_, c);
        const Eigen::Matrix<double, 2, Eigen::Dynamic> Jxy = (R_WS * J6_.topRows(3)).topRows(2);
        for (const auto& e : t.edges_W) J.row(r++) = e.x() * Jxy.row(0) + e.y() * Jxy.row(1);
      }
    }
    robot::com_jacobian(m_, data_, J3_);
    for (size_t e = 0; e < polygon_.vertices.size(); ++e) {
      const Eigen::Vector2d n = inward_normal(e);
      J.row(r++) = n.x() * J3_.row(0) + n.y() * J3_.row(1);
    }
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index*, Ipopt::Index*,
              Ipopt::Number*) override {
    return false;  // limited-memory quasi-Newton
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    best_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
  }

  const Eigen::VectorXd& solution() const { return best_; }

 private:
  void update(const Ipopt::Number* x, bool new_x) {
    if (!new_x && have_) return;
    robot::forward_kinematics(m_, data_, Eigen::Map<const Eigen::VectorXd>(x, n_), root_);
    have_ = true;
  }
  // Polygon vertices are counter-clockwise: the inward normal of edge (a, b) is the left normal.
  Eigen::Vector2d inward_normal(size_t e) const {
    const auto& v = polygon_.vertices;
    const Eigen::Vector2d d = (v[(e + 1) % v.size()] - v[e]).normalized();
    return {-d.y(), d.x()};
  }
  double edge_distance(size_t e, const Eigen::Vector2d& c) const {
    return inward_normal(e).dot(c - polygon_.vertices[e]);
  }

  const robot::RobotModel& m_;
  robot::Root root_;
  int right_link_;
  Eigen::Isometry3d right_X_LE_, X_SR_;
  bool right_fixed_ = true;
  std::vector<TargetData> targets_;
  robot::SupportPolygon polygon_;
  Eigen::VectorXd q_ref_, q0_;  // the posture cost's reference (the rest posture), the seed
  robot::RobotData data_;
  Jacobian6 J6_;
  Jacobian3 J3_;
  Eigen::VectorXd best_;
  int n_ = 0, rows_ = 0;
  bool have_ = false;
  BudgetClock clock_ = BudgetClock::thread_cpu;
  double deadline_s_ = std::numeric_limits<double>::infinity();
  std::chrono::steady_clock::time_point wall_deadline_ =
      std::chrono::steady_clock::time_point::max();
};

}  // namespace

// One Ipopt application with its problem, reused across solves of the same structure: creating
// an application, reading its options and starting MUMPS cost about 1 ms per solve, which
// ReOptimizeTNLP skips.
struct WholeBodyIk::Workspace {
  int support_key = 0;  // Support::key: the root and the held foot are part of the problem
  int rows = 0;
  Ipopt::SmartPtr<Problem> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  bool optimized = false;  // OptimizeTNLP has run once: later solves re-optimize
};

WholeBodyIk::~WholeBodyIk() = default;

std::unique_ptr<WholeBodyIk::Workspace> WholeBodyIk::acquire(int support_key, int rows) const {
  std::lock_guard lock(pool_mutex_);
  for (auto it = pool_.begin(); it != pool_.end(); ++it) {
    if ((*it)->support_key == support_key && (*it)->rows == rows) {
      auto ws = std::move(*it);
      pool_.erase(it);
      return ws;
    }
  }
  return nullptr;
}

void WholeBodyIk::release(std::unique_ptr<Workspace> ws) const {
  std::lock_guard lock(pool_mutex_);
  if (pool_.size() >= kMaxWorkspaces) pool_.erase(pool_.begin());  // the least recently used
  pool_.push_back(std::move(ws));
}

Target target_of(const affordances::Hypothesis& h) {
  Target t;
  t.end_effector = h.end_effector;
  t.tsr = h.tsr;
  t.name = fmt::format("h{} {} {}", h.id, h.affordance, h.end_effector);
  for (const auto& c : h.best) t.pose_hints.push_back(c.X_SE);
  if (h.affordance != "grasp") t.outline_W = h.outline_W;
  t.primitive = h.primitive;
  return t;
}

const char* to_string(Result::Status s) {
  return s == Result::Status::solved ? "solved" : "infeasible";
}

WholeBodyIk::WholeBodyIk(const robot::Robot& robot, Options options)
    : robot_(robot), options_(std::move(options)), collision_(robot.model, robot.description) {
  const auto& lf = robot.description.end_effector(options_.left_foot);
  const auto& rf = robot.description.end_effector(options_.right_foot);
  const robot::Stance stance = robot::double_support_stance(
      robot, options_.stance_width_m, options_.left_foot, options_.right_foot);
  X_SL_ = stance.X_S_left;
  X_SR_ = stance.X_S_right;
  left_root_ = robot::Root{lf.link, X_SL_ * lf.X_LE.inverse()};
  right_link_ = rf.link;
  right_X_LE_ = rf.X_LE;
  std::vector<Eigen::Vector3d> both = stance.left_contacts_S;
  both.insert(both.end(), stance.right_contacts_S.begin(), stance.right_contacts_S.end());
  supports_[0] = {left_root_, true, both, 0};
  supports_[1] = {left_root_, false, stance.left_contacts_S, 1};
  supports_[2] = {robot::Root{rf.link, X_SR_ * rf.X_LE.inverse()}, false, stance.right_contacts_S,
                  2};
}

const WholeBodyIk::Support& WholeBodyIk::support_of(const Request& req) const {
  const auto targets = [&](const std::string& foot) {
    return std::any_of(req.targets.begin(), req.targets.end(),
                       [&](const Target& t) { return t.end_effector == foot; });
  };
  const bool right = targets(options_.right_foot), left = targets(options_.left_foot);
  if (right && left)
    throw std::invalid_argument(
        fmt::format("both feet ('{}', '{}') are targets: one of them must stand",
                    options_.left_foot, options_.right_foot));
  return supports_[right ? 1 : left ? 2 : 0];
}

std::vector<Residual> WholeBodyIk::residuals(const Eigen::VectorXd& q, const Request& req,
                                             double* stability) const {
  const auto& m = robot_.model;
  robot::RobotData data(m);
  const Support& sup = support_of(req);
  robot::forward_kinematics(m, data, q, sup.root);
  std::vector<Residual> out;
  const double tp = options_.position_tolerance_m, tr = options_.orientation_tolerance_rad;
  const bool right_fixed = sup.right_fixed;
  if (right_fixed) {
    const Eigen::Isometry3d X_R = robot::frame_pose(m, data, right_link_) * right_X_LE_;
    out.push_back({"right foot position", (X_R.translation() - X_SR_.translation()).norm(), tp});
    out.push_back({"right foot orientation",
                   Eigen::AngleAxisd(X_R.linear() * X_SR_.linear().transpose()).angle(), tr});
  }
  for (const auto& td : target_data(robot_.description, req)) {
    const Target& t = *td.target;
    const Eigen::Isometry3d X_SEp = robot::frame_pose(m, data, td.link) * td.X_LEp;
    const Eigen::Vector3d p_w = t.tsr.X_SW.inverse() * X_SEp.translation();
    double outside = 0;
    for (int i = 0; i < 3; ++i) {
      outside = std::max({outside, t.tsr.bounds(i, 0) - p_w[i], p_w[i] - t.tsr.bounds(i, 1)});
    }
    out.push_back({t.name + " position", outside, tp});
    const Eigen::Matrix3d R_wE = t.tsr.X_SW.linear().transpose() * X_SEp.linear();
    const RotationKind kind = rotation_kind(t.tsr);
    if (kind == RotationKind::fixed) {
      out.push_back({t.name + " orientation", Eigen::AngleAxisd(R_wE).angle(), tr});
    } else if (kind == RotationKind::free_about_z) {
      out.push_back({t.name + " axis", std::acos(std::clamp(R_wE(2, 2), -1.0, 1.0)), tr});
    }
    if (td.contact_rows() > 0) {
      const double inside = contact_clearance(td, robot::frame_pose(m, data, td.link));
      out.push_back(
          {t.name + " contacts inside the outline", std::max(0.0, td.margin - inside), tp});
    }
  }
  const robot::SupportPolygon poly = robot::support_polygon(sup.contacts_S);
  const Eigen::Vector3d c = robot::center_of_mass(m, data);
  const double inside = robot::signed_distance(poly, c.head<2>());
  out.push_back({"stability margin", std::max(0.0, req.stability_margin_m - inside), tp});
  if (!req.obstacles.empty()) {
    const ScenePair w =
        worst_penetration(robot::link_shapes(m, data), req.obstacles, scene_rules(req));
    out.push_back({w.value_m > 0 ? fmt::format("scene collision {} / {}", m.links()[w.link].name,
                                               req.obstacles[w.obstacle].name)
                                 : std::string("scene collision"),
                   std::max(0.0, w.value_m), 0.0, true});
  }
  std::pair<int, int> pair;
  const bool collides = collision_.in_collision(m, data, &pair);
  out.push_back({collides ? fmt::format("self-collision {} / {}", m.links()[pair.first].name,
                                        m.links()[pair.second].name)
                          : std::string("self-collision"),
                 collides ? 1.0 : 0.0, 0.0, true});
  if (stability) *stability = robot::stability_index(poly, c.head<2>());
  const auto path = path_residuals(q, req);
  out.insert(out.end(), path.begin(), path.end());
  return out;
}

std::vector<Residual> WholeBodyIk::path_residuals(const Eigen::VectorXd& q,
                                                  const Request& req) const {
  const auto& m = robot_.model;
  if (!req.check_path || req.initial.size() != m.dof() || q.size() != m.dof()) return {};
  const Support& sup = support_of(req);
  const SceneRules rules = scene_rules(req);
  const double span = (q - req.initial).cwiseAbs().maxCoeff();
  const int steps = std::max(1, static_cast<int>(std::ceil(span / req.path_step_rad)));
  robot::RobotData data(m);
  ScenePair worst;
  worst.value_m = 0;
  double worst_s = 0;
  std::optional<std::pair<double, std::pair<int, int>>> self;  // (s, links) of the first one
  for (int i = 1; i < steps; ++i) {  // the ends: where the robot is, and the solution itself
    const double s = static_cast<double>(i) / steps;
    robot::forward_kinematics(m, data, req.initial + s * (q - req.initial), sup.root);
    if (!req.obstacles.empty()) {
      const ScenePair w = worst_penetration(robot::link_shapes(m, data), req.obstacles, rules);
      if (w.value_m > worst.value_m) {
        worst = w;
        worst_s = s;
      }
    }
    std::pair<int, int> pair;
    if (!self && collision_.in_collision(m, data, &pair)) self.emplace(s, pair);
  }
  const auto at = [](double s) { return fmt::format("{:.0f} % of the way", 100 * s); };
  std::vector<Residual> out;
  out.push_back({worst.value_m > 0 ? fmt::format("path: scene collision {} / {} at {}",
                                                 m.links()[worst.link].name,
                                                 req.obstacles[worst.obstacle].name, at(worst_s))
                                   : std::string("path: scene collision"),
                 worst.value_m, 0.0, true});
  out.push_back(
      {self ? fmt::format("path: self-collision {} / {} at {}", m.links()[self->second.first].name,
                          m.links()[self->second.second].name, at(self->first))
            : std::string("path: self-collision"),
       self ? 1.0 : 0.0, 0.0, true});
  return out;
}

SceneRules WholeBodyIk::scene_rules(const Request& req) const {
  SceneRules r;
  r.collision_tolerance_m = req.collision_tolerance_m;
  r.contact_tolerance_m = req.contact_tolerance_m;
  const auto& m = robot_.model;
  const Support& sup = support_of(req);
  r.unchecked_links.push_back(shaped_link(m, sup.root.link));
  if (sup.right_fixed) r.unchecked_links.push_back(shaped_link(m, right_link_));
  for (const auto& t : req.targets) {
    if (t.primitive < 0) continue;
    const int effector = shaped_link(m, robot_.description.end_effector(t.end_effector).link);
    // The link that carries the hand or foot (forearm, shank) ends at the wrist or ankle, within a
    // palm's or sole's thickness of what it is pressed on: a palm flat on a wall put the forearm's
    // capsule 8.6 mm into it (the swing door's lean), deeper than any other link may reach.
    const int carrier =
        effector >= 0 ? shaped_link(m, m.links()[static_cast<std::size_t>(effector)].parent) : -1;
    const auto seconds = second_perceptions(req.obstacles, t.primitive);
    for (const int link : {effector, carrier}) {
      if (link < 0) continue;
      r.contacts.emplace_back(link, t.primitive);
      for (const int other : seconds) r.ignored.emplace_back(link, other);
    }
  }
  return r;
}

namespace {

// What a solution looks like from outside: each target's TCP and, with a scene, its clearance.
void describe_solution(const robot::Robot& robot, const robot::Root& root, const Request& req,
                       const SceneRules& rules, Result& r) {
  if (r.q.size() != robot.model.dof()) return;
  robot::RobotData data(robot.model);
  robot::forward_kinematics(robot.model, data, r.q, root);
  for (const auto& t : req.targets) {
    const auto& e = robot.description.end_effector(t.end_effector);
    r.X_SE.push_back(robot::frame_pose(robot.model, data, e.link) * e.X_LE);
  }
  if (req.obstacles.empty()) return;
  const ScenePair c =
      smallest_clearance(robot::link_shapes(robot.model, data), req.obstacles, rules);
  r.scene_clearance_m = c.value_m;
  if (c.link >= 0)
    r.scene_clearance_between =
        fmt::format("{} / {}", robot.model.links()[c.link].name, req.obstacles[c.obstacle].name);
}

}  // namespace

bool WholeBodyIk::damped_least_squares(const Request& req, Eigen::VectorXd& q,
                                       int max_iterations) const {
  const auto& m = robot_.model;
  const Support& sup = support_of(req);
  const bool right_fixed = sup.right_fixed;
  const auto poly = robot::shrink(robot::support_polygon(sup.contacts_S), req.stability_margin_m);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& v : poly.vertices) centre += v;
  if (!poly.vertices.empty()) centre /= static_cast<double>(poly.vertices.size());
  std::vector<std::pair<int, Eigen::Isometry3d>> tasks;  // (link, X_LE') and the goal below
  std::vector<Eigen::Isometry3d> goals;
  if (right_fixed) {
    tasks.emplace_back(right_link_, right_X_LE_);
    goals.push_back(X_SR_);
  }
  for (const auto& t : req.targets) {
    const auto& e = robot_.description.end_effector(t.end_effector);
    tasks.emplace_back(e.link, e.X_LE);
    goals.push_back(t.tsr.X_SW * t.tsr.T_we);
  }
  robot::RobotData d(m);
  Jacobian6 J6(6, m.dof());
  Jacobian3 J3(3, m.dof());
  const int rows = 6 * static_cast<int>(tasks.size()) + 2;
  Eigen::MatrixXd J(rows, m.dof());
  Eigen::VectorXd e(rows);
  constexpr double kDamping2 = 1e-4;  // lambda^2 of the damped pseudo-inverse
  constexpr double kCoMGain = 0.5;    // fraction of the way back to the polygon's centre per step
  if (q.size() != m.dof()) q = robot_.description.rest_posture;  // else: the caller's start
  for (int it = 0; it < max_iterations; ++it) {
    robot::forward_kinematics(m, d, q, sup.root);
    for (size_t k = 0; k < tasks.size(); ++k) {
      const Eigen::Isometry3d X = robot::frame_pose(m, d, tasks[k].first) * tasks[k].second;
      e.segment<3>(6 * k) = goals[k].translation() - X.translation();
      e.segment<3>(6 * k + 3) = rotvec(goals[k].linear() * X.linear().transpose());
      robot::frame_jacobian(m, d, tasks[k].first, J6, tasks[k].second.translation());
      J.middleRows(6 * k, 6) = J6;
    }
    const Eigen::Vector3d c = robot::center_of_mass(m, d);
    const bool inside = poly.vertices.size() < 3 || robot::signed_distance(poly, c.head<2>()) >= 0;
    if (inside) {
      J.bottomRows(2).setZero();
      e.tail<2>().setZero();
    } else {
      robot::com_jacobian(m, d, J3);
      J.bottomRows(2) = J3.topRows(2);
      e.tail<2>() = kCoMGain * (centre - c.head<2>());
    }
    if (e.head(rows - 2).cwiseAbs().maxCoeff() < 0.1 * options_.position_tolerance_m && inside)
      break;
    const Eigen::VectorXd dq =
        J.transpose() *
        (J * J.transpose() + kDamping2 * Eigen::MatrixXd::Identity(rows, rows)).ldlt().solve(e);
    q += dq;
    for (int j = 0; j < m.dof(); ++j)
      q[j] = std::clamp(q[j], m.limits()[j].lower, m.limits()[j].upper);
  }
  for (const auto& r : residuals(q, req, nullptr)) {
    if (!r.satisfied()) return false;
  }
  return true;
}

namespace {

// The request's start and path settings (std::invalid_argument naming what is wrong).
void check_start(const Request& req, int dof) {
  if (req.initial.size() != 0 && (req.initial.size() != dof || !req.initial.allFinite()))
    throw std::invalid_argument(fmt::format(
        "the initial configuration has {} values, the robot {} joints", req.initial.size(), dof));
  if (req.check_path && req.initial.size() == 0)
    throw std::invalid_argument("check_path needs the initial configuration (the path's start)");
  if (req.check_path && !(req.path_step_rad > 0 && std::isfinite(req.path_step_rad)))
    throw std::invalid_argument(
        fmt::format("path_step_rad must be positive and finite, not {}", req.path_step_rad));
}

// The Ipopt application of a workspace, with afford's options and then the caller's.
Ipopt::SmartPtr<Ipopt::IpoptApplication> make_ipopt(const Options& options) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("hessian_approximation", "limited-memory");
  // The first seed (damped least squares) is usually close to a solution: a monotone barrier that
  // starts small keeps Ipopt near it instead of first pushing it into the interior (the
  // warm-start advice of Ipopt's documentation).
  o.SetStringValue("mu_strategy", "monotone");
  o.SetNumericValue("mu_init", 1e-4);
  // Every MUMPS call costs a fixed ~10 us of bookkeeping (MUMPS 5.5 walks its structure with
  // Fortran string compares: 40 % of a solve in perf), and the L-BFGS update takes two back-solves
  // per stored pair: a short history and no forced refinement step halve the calls. 300 targets:
  // median 8.6 -> 7.2 ms, same success.
  o.SetIntegerValue("limited_memory_max_history", 3);
  o.SetIntegerValue("min_refinement_steps", 0);
  // Far below the FK check's tolerances (1 mm, 0.01 rad), which decide success.
  o.SetNumericValue("tol", 1e-4);
  o.SetNumericValue("constr_viol_tol", 1e-4);
  o.SetIntegerValue("max_iter", 300);
  // Success is decided by the FK check of the constraints, not by the optimality of the posture
  // cost: an iterate that is feasible (1e-4) and nearly optimal (1e-2) for 3 iterations in a row
  // is taken. ik_bench, one hand, 150 targets, same run: median 35.7 -> 22.4 ms, success 96.7 ->
  // 98.0 % (fewer seeds run into max_iter).
  o.SetNumericValue("acceptable_tol", 1e-2);
  o.SetNumericValue("acceptable_constr_viol_tol", 1e-4);
  o.SetIntegerValue("acceptable_iter", 3);
  for (const auto& x : options.ipopt_options) {
    if (!set_ipopt_option(o, x))
      throw std::invalid_argument(fmt::format("Ipopt option '{}': expected a known name=value", x));
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("Ipopt could not be initialised");
  return app;
}

}  // namespace

std::vector<Eigen::VectorXd> WholeBodyIk::seeds(const Request& req) const {
  const auto& m = robot_.model;
  // A damped-least-squares solution (cheap, often nearly right; Ipopt then enforces the bounds and
  // inequalities exactly), the caller's configuration, towards the maps' proposed poses, the rest
  // posture, the caller's extra seeds, then random ones.
  Eigen::VectorXd q_dls = req.initial;
  damped_least_squares(req, q_dls, kSeedIterations);
  std::vector<Eigen::VectorXd> seeds = {q_dls};
  if (req.initial.size() != 0) seeds.push_back(req.initial);
  // The maps' proposed poses (Sec. 3.3): a damped-least-squares seed towards each, in turn.
  for (size_t k = 0; k < req.targets.size(); ++k) {
    const auto& hints = req.targets[k].pose_hints;
    for (size_t h = 0; h < std::min(hints.size(), kMaxHintsPerTarget); ++h) {
      if (!hints[h].matrix().allFinite())
        throw std::invalid_argument(
            fmt::format("target '{}': pose hint {} is not finite", req.targets[k].name, h));
      Request towards = req;
      towards.targets[k].tsr.X_SW = hints[h] * req.targets[k].tsr.T_we.inverse();
      Eigen::VectorXd q;
      damped_least_squares(towards, q, kSeedIterations);
      seeds.push_back(q);
    }
  }
  seeds.push_back(robot_.description.rest_posture);
  seeds.insert(seeds.end(), req.extra_seeds.begin(), req.extra_seeds.end());
  auto rng = SplitMix64::for_item(req.seed, 0);
  const int fixed_seeds =
      static_cast<int>(seeds.size()) - 1;  // the random ones fill up to max_seeds
  while (static_cast<int>(seeds.size()) < std::max(req.max_seeds, fixed_seeds) + 1) {
    Eigen::VectorXd q(m.dof());
    for (int j = 0; j < m.dof(); ++j) {
      // Random within the limits, half way towards the rest posture (far seeds rarely converge).
      const double u =
          m.limits()[j].lower + rng.uniform() * (m.limits()[j].upper - m.limits()[j].lower);
      q[j] = 0.5 * (u + robot_.description.rest_posture[j]);
    }
    seeds.push_back(q);
  }
  return seeds;
}

// An instrumented build (-DAFFORD_SANITIZE: cmake/AffordCompileOptions.cmake) computes several
// times slower; there a budget buys the compute it buys in an uninstrumented build.
#ifndef AFFORD_BUILD_SLOWDOWN
#define AFFORD_BUILD_SLOWDOWN 1
#endif

double effective_budget_s(double time_budget_s) {
  return time_budget_s * AFFORD_BUILD_SLOWDOWN;
}

Result WholeBodyIk::solve(const Request& req) const {
  const auto t0 = std::chrono::steady_clock::now();
  const double budget_t0 = budget_now_s(options_.budget_clock);
  const double budget_s = effective_budget_s(req.time_budget_s);
  const auto& m = robot_.model;
  const std::vector<TargetData> targets = target_data(robot_.description, req);
  // A target on a foot (a step, Fig. 9/10) frees it: the other sole alone supports the robot.
  const Support& sup = support_of(req);
  const bool right_fixed = sup.right_fixed;
  const robot::SupportPolygon poly =
      robot::shrink(robot::support_polygon(sup.contacts_S), req.stability_margin_m);
  check_start(req, m.dof());
  Result best;
  double best_violation = std::numeric_limits<double>::infinity();
  bool spread = false;  // a seed's solution collided: later seeds keep to their own posture
  std::unique_ptr<Workspace> ws;
  // Back to the pool however this ends (an exception too: the workspace is still sound).
  struct Release {
    const WholeBodyIk& self;
    std::unique_ptr<Workspace>& ws;
    ~Release() {
      if (ws) self.release(std::move(ws));
    }
  } release_guard{*this, ws};
  const auto wall_end = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(kCpuBudgetWallCeiling * budget_s));
  for (const auto& q0 : seeds(req)) {
    const double elapsed = budget_now_s(options_.budget_clock) - budget_t0;
    if (elapsed >= budget_s || std::chrono::steady_clock::now() >= wall_end) break;
    if (!ws) {
      ws = acquire(sup.key, Problem::count_rows(right_fixed, targets, poly));
      if (ws) {
        ws->nlp->reset(targets, poly, q0);
      } else {
        ws = std::make_unique<Workspace>();
        ws->support_key = sup.key;
        ws->nlp = new Problem(m, sup.root, right_link_, right_X_LE_, X_SR_, right_fixed, targets,
                              poly, robot_.description.rest_posture, q0);
        ws->rows = ws->nlp->rows();
        ws->app = make_ipopt(options_);
      }
    } else {
      ws->nlp->set_seed(q0);
    }
    Problem* nlp = Ipopt::GetRawPtr(ws->nlp);
    // The posture cost pulls every seed to the same optimum: once that collides, each later seed
    // is pulled towards itself instead (its nearest configuration on the constraints), so that
    // the seeds spread over the targets' regions and the arm's redundancy.
    nlp->set_reference(spread ? q0 : robot_.description.rest_posture);
    // At least 50 ms per seed, as before: a seed cut off at once would be a wasted set-up.
    nlp->set_deadline(
        options_.budget_clock,
        budget_now_s(options_.budget_clock) + std::max(0.05, budget_s - elapsed),
        std::max(wall_end, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
    const Ipopt::ApplicationReturnStatus status =
        ws->optimized ? ws->app->ReOptimizeTNLP(ws->nlp) : ws->app->OptimizeTNLP(ws->nlp);
    ws->optimized = true;
    ++best.seeds_tried;
    const SeedOutcome outcome =
        keep_if_better(nlp->solution(), req, static_cast<int>(status), best, best_violation);
    if (outcome == SeedOutcome::solved) {
      best.status = Result::Status::solved;
      break;
    }
    spread |= outcome == SeedOutcome::collides;
  }
  describe_solution(robot_, sup.root, req, scene_rules(req), best);
  best.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

WholeBodyIk::SeedOutcome WholeBodyIk::keep_if_better(const Eigen::VectorXd& q, const Request& req,
                                                     int ipopt_status, Result& best,
                                                     double& best_violation) const {
  double stab = 0;
  const auto res = residuals(q, req, &stab);
  double violation = 0;
  bool ok = true, constraints_ok = true;
  for (const auto& r : res) {
    violation += r.value;
    ok &= r.satisfied();
    constraints_ok &= r.collision || r.satisfied();
  }
  if (violation < best_violation || ok) {
    best_violation = violation;
    best.q = q;
    best.residuals = res;
    best.stability_index = stab;
    best.solver_status = fmt::format("Ipopt status {}", ipopt_status);
  }
  return ok ? SeedOutcome::solved : constraints_ok ? SeedOutcome::collides : SeedOutcome::violates;
}

}  // namespace afford::ik
