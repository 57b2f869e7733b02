// afford ik solve SCENE: the scene seen by the robot's camera -> perception -> affordance
// hypotheses; then the whole-body IK of the hypotheses chosen by id (without --hypotheses: the list
// to choose from).
#include "ik_cmd.hpp"

#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/affordances/hypotheses.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/ik/ik.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/perception/sim_view.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/raycast.hpp>
#include <afford/sim/scene.hpp>

#include "guarded.hpp"
#include "validators.hpp"

namespace afford::cli {
namespace {

namespace aff = afford::affordances;

struct Options {
  std::string scene, camera = "robot_head", robot = aff::default_robot_path(),
                     rules = aff::default_rules_path();
  std::vector<double> stance{0.0, 0.0};
  std::vector<int> hypotheses;
  std::vector<std::string> maps;
  double budget = 2.0, margin = 0.02;
  uint64_t seed = 1;
  bool json = false;
};

int solve(const Options& o) {
  if (o.stance.size() != 2) throw std::invalid_argument("--stance takes x,y");
  const auto scene = sim::Scene::load(o.scene);
  const auto& cam = scene.camera(o.camera);
  const auto cloud =
      perception::to_cloud(sim::Camera().render(sim::RayCaster(scene), cam.X_WC, o.seed));
  perception::Segmenter seg;
  const auto prims = seg.segment(cloud, perception::up_in_camera(scene, cam.X_WC)).primitives;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(o.stance[0], o.stance[1], 0.0);
  const Eigen::Isometry3d X_SC = X_WS.inverse() * cam.X_WC;
  const auto robot = robot::Robot::load(o.robot);
  std::shared_ptr<const reachability::MapStore> store;
  if (!o.maps.empty())
    store = std::make_shared<reachability::MapStore>(o.maps, robot.model.name(),
                                                     robot.model.urdf_hash());
  const aff::HypothesisGenerator gen(aff::RuleSet::load(o.rules), robot.description, store);
  const auto hs = gen.generate(prims, X_SC);
  if (o.hypotheses.empty()) {
    fmt::print("{} primitives, {} hypotheses (choose with --hypotheses ID,...):\n", prims.size(),
               hs.size());
    for (const auto& h : hs) {
      const Eigen::Vector3d p = h.tsr.X_SW.translation();
      fmt::print("  h{:<3} {:<8} {:<11} primitive #{:<3} at ({:+.2f}, {:+.2f}, {:+.2f}) m{}\n",
                 h.id, h.affordance, h.end_effector, h.primitive, p.x(), p.y(), p.z(),
                 store ? fmt::format("  stability {:.2f}{}", h.best_stability,
                                     h.reachable ? " REACHABLE" : "")
                       : "");
    }
    return kExitOk;
  }
  ik::Request req;
  req.time_budget_s = o.budget;
  req.stability_margin_m = o.margin;
  for (int id : o.hypotheses) {
    if (id < 0 || id >= static_cast<int>(hs.size())) {
      throw std::invalid_argument(fmt::format("no hypothesis h{} (there are {})", id, hs.size()));
    }
    req.targets.push_back(ik::target_of(hs[id]));
  }
  const ik::WholeBodyIk solver(robot);
  const auto r = solver.solve(req);
  if (o.json) {
    nlohmann::ordered_json j;
    j["status"] = ik::to_string(r.status);
    j["solve_time_s"] = r.solve_time_s;
    j["seeds_tried"] = r.seeds_tried;
    j["stability_index"] = r.stability_index;
    for (const auto& x : r.residuals)
      j["residuals"].push_back(
          {{"name", x.name}, {"value", x.value}, {"satisfied", x.satisfied()}});
    for (int k = 0; k < robot.model.dof(); ++k) j["q"][robot.model.joint_names()[k]] = r.q[k];
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print("{} in {:.2f} s ({} seeds, {}), stability index {:.2f}\n", ik::to_string(r.status),
               r.solve_time_s, r.seeds_tried, r.solver_status, r.stability_index);
    for (const auto& x : r.residuals)
      fmt::print("  {:<40} {:.5f} {}\n", x.name, x.value, x.satisfied() ? "ok" : "VIOLATED");
    for (int k = 0; k < robot.model.dof(); ++k)
      fmt::print("  {} = {:+.4f}\n", robot.model.joint_names()[k], r.q[k]);
  }
  return r.status == ik::Result::Status::solved ? kExitOk : kExitFailure;
}

}  // namespace

void add_ik_commands(CLI::App& app, int& rc) {
  auto* ik = app.add_subcommand("ik", "whole-body inverse kinematics");
  ik->require_subcommand(1);
  auto o = std::make_shared<Options>();
  auto* s = ik->add_subcommand("solve",
                               "IK of affordance hypotheses of a scene seen by the robot's camera");
  s->add_option("scene", o->scene, "scene file")->required()->check(CLI::ExistingFile);
  s->add_option("--camera", o->camera, "the scene's camera (the robot's head)")
      ->capture_default_str();
  s->add_option("--stance", o->stance, "where the robot stands in the scene: x,y (m; facing +x)")
      ->delimiter(',')
      ->expected(2);
  s->add_option("--hypotheses", o->hypotheses, "ids of the hypotheses to utilise (none: list them)")
      ->delimiter(',');
  s->add_option("--maps", o->maps, "reachability maps (to show which hypotheses are reachable)")
      ->delimiter(',');
  s->add_option("--robot", o->robot, "robot description")->capture_default_str();
  s->add_option("--rules", o->rules, "affordance rules")->capture_default_str();
  s->add_option("--budget", o->budget, "time budget (s)")->capture_default_str();
  s->add_option("--margin", o->margin, "stability margin (m)")->capture_default_str();
  s->add_option("--seed", o->seed, "camera noise seed")->check(kCount)->capture_default_str();
  s->add_flag("--json", o->json, "JSON output");
  s->callback([o, &rc] {
    rc = guarded<sim::SceneError, aff::RulesError, robot::ModelError, reachability::MapError,
                 perception::InputError>("afford ik solve", [&] { return solve(*o); });
  });
}

}  // namespace afford::cli
