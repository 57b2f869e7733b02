// Whole-body IK over feasible targets: success rate and solve time (median, p95) for one hand TSR
// and for hand + foot TSRs, static stability on, with the scene check off and on (issue 17: a floor
// and a wall ahead as perceived planes' obstacles; the targets' own configurations clear them), and
// a plain damped-least-squares Jacobian IK with CoM projection on the same targets. One thread.
//
//   build/bin/ik_bench [--targets 1000] [--budget 1.0]
#include <algorithm>
#include <chrono>
#include <cstdlib>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <afford/ik/ik.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/robot/collision.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/stability.hpp>

namespace {

namespace rb = afford::robot;
using Clock = std::chrono::steady_clock;

struct Case {
  std::vector<afford::ik::Target> targets;
};

struct Stats {
  int n = 0, ok = 0;
  std::vector<double> ms;
  void add(bool success, double t) {
    ++n;
    ok += success;
    if (success) ms.push_back(t);
  }
  std::string row(const std::string& name) {
    std::sort(ms.begin(), ms.end());
    const double med = ms.empty() ? 0 : ms[ms.size() / 2];
    const double p95 =
        ms.empty() ? 0
                   : ms[std::min(ms.size() - 1,
                                 static_cast<size_t>(0.95 * static_cast<double>(ms.size())))];
    return fmt::format("| {} | {} | {:.1f} % | {:.1f} | {:.1f} |", name, n,
                       100.0 * ok / std::max(1, n), med, p95);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"whole-body IK benchmark"};
  int n_targets = 1000;
  double budget = 1.0;
  app.add_option("--targets", n_targets, "feasible targets per case")->capture_default_str();
  app.add_option("--budget", budget, "time budget per solve (s)")->capture_default_str();
  std::vector<std::string> ipopt;
  app.add_option("--ipopt", ipopt, "extra Ipopt option name=value (repeatable)");
  bool hand_only = false;
  app.add_flag("--hand-only", hand_only, "only the one-hand case (tuning runs)");
  CLI11_PARSE(app, argc, argv);
  const auto robot =
      rb::Robot::load(std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml");
  afford::ik::Options ik_options;
  ik_options.ipopt_options = ipopt;
  const afford::ik::WholeBodyIk solver(robot, ik_options);
  // Feasible targets: FK of valid samples of stability >= 0.3 (hand: double support; hand + foot:
  // the right foot's stepping samples, single support on the left sole, and the right hand there).
  // The scene: the floor (a perceived plane's box under z = 0) and a wall 0.75 m ahead.
  const auto obstacle = [](const char* name, Eigen::Vector3d p, Eigen::Vector3d size) {
    afford::ik::Obstacle o;
    o.name = name;
    o.shape = {rb::CollisionShape::Kind::box, Eigen::Matrix3d::Identity(), p, size};
    return o;
  };
  const double t = afford::ik::kPlaneObstacleThicknessM;
  const std::vector<afford::ik::Obstacle> scene = {
      obstacle("floor", {0, 0, -t / 2}, {4, 4, t}),
      obstacle("wall", {0.75 + t / 2, 0, 1.1}, {t, 4, 2.2})};
  const auto clear_of_scene = [&](const Eigen::VectorXd& q, const afford::ik::Request& req) {
    rb::RobotData d(robot.model);
    rb::forward_kinematics(robot.model, d, q, solver.root(req));
    return afford::ik::worst_penetration(rb::link_shapes(robot.model, d), scene,
                                         solver.scene_rules(req))
               .value_m <= 0;
  };
  // eef's samples, with `hand`'s pose there when given (a step: the other foot stands).
  const auto make = [&](const std::string& eef, const std::string& hand) {
    afford::reachability::GenerationOptions o;
    o.end_effector = eef;
    const afford::reachability::Generator gen(robot, o);
    std::vector<Case> cases;
    const bool with_hand = !hand.empty();
    const auto& rh = robot.description.end_effector(with_hand ? hand : "right_hand");
    rb::RobotData d(robot.model);
    for (uint64_t i = 0; static_cast<int>(cases.size()) < n_targets; ++i) {
      const auto s = gen.sample(i);
      if (!s.valid || s.quality < 0.3) continue;
      Case c;
      afford::ik::Target t;
      t.end_effector = eef;
      t.name = eef;
      t.tsr.X_SW = s.X_SE;
      c.targets.push_back(t);
      if (with_hand) {
        afford::ik::Request step;
        step.targets = c.targets;
        rb::forward_kinematics(robot.model, d, s.q, solver.root(step));
        afford::ik::Target h;
        h.end_effector = hand;
        h.name = hand;
        h.tsr.X_SW = rb::frame_pose(robot.model, d, rh.link) * rh.X_LE;
        c.targets.push_back(h);
      }
      afford::ik::Request req;
      req.targets = c.targets;
      if (!clear_of_scene(s.q, req)) continue;  // feasible with the scene too, by construction
      cases.push_back(c);
    }
    return cases;
  };
  fmt::print(
      "| case | targets | success | median (ms) | p95 (ms) |\n| --- | --- | --- | --- | --- |\n");
  std::vector<std::pair<std::string, std::vector<Case>>> all;
  all.emplace_back("one hand TSR", make("right_hand", ""));
  if (!hand_only) {
    all.emplace_back("hand + foot TSRs", make("right_foot", "right_hand"));
    all.emplace_back("left hand + left foot TSRs", make("left_foot", "left_hand"));
  }
  for (const auto& [name, cases] : all) {
    Stats ours, with_scene, base;
    for (const auto& c : cases) {
      afford::ik::Request req;
      req.targets = c.targets;
      req.time_budget_s = budget;
      auto t0 = Clock::now();
      const auto r = solver.solve(req);
      ours.add(r.status == afford::ik::Result::Status::solved,
               std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      afford::ik::Request scene_req = req;
      scene_req.obstacles = scene;
      t0 = Clock::now();
      const auto rs = solver.solve(scene_req);
      with_scene.add(rs.status == afford::ik::Result::Status::solved,
                     std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      if (std::getenv("IK_BENCH_VERBOSE") && r.status != afford::ik::Result::Status::solved) {
        std::string why;
        for (const auto& x : r.residuals) {
          if (!x.satisfied()) why += fmt::format(" {}={:.4f}", x.name, x.value);
        }
        fmt::print(stderr, "{}: unsolved after {} seeds, {:.0f} ms:{}\n", name, r.seeds_tried,
                   r.solve_time_s * 1e3, why);
      }
      Eigen::VectorXd q;
      t0 = Clock::now();
      const bool ok = solver.damped_least_squares(req, q);
      base.add(ok, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    fmt::print("{}\n{}\n{}\n", ours.row(name + ": Ipopt (afford_ik)"),
               with_scene.row(name + ": Ipopt, scene on (floor + wall)"),
               base.row(name + ": damped least squares"));
    std::fflush(stdout);
  }
  return 0;
}
