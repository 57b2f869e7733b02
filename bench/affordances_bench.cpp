// Latency from Primitives to AffordanceHypotheses (Table 1 rules, Eq. 5/6 over every surface point,
// best-k poses, TSRs) on the shipped scenes' robot_head views, one thread. Maps: generated at the
// start (10 cm, 324 orientations, both hands and the right foot), or given with --maps.
//
//   build/bin/affordances_bench [--repeat 50] [--maps a.afrm,b.afrm,...]
#include <algorithm>
#include <chrono>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <afford/affordances/hypotheses.hpp>
#include <afford/perception/sim_view.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/raycast.hpp>
#include <afford/sim/scene.hpp>

namespace {
namespace aff = afford::affordances;
namespace reach = afford::reachability;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"affordance extraction latency"};
  int repeat = 50;
  std::vector<std::string> maps;
  double resolution = aff::HypothesisOptions{}.surface_resolution_m;
  app.add_option("--repeat", repeat, "runs per scene")->capture_default_str();
  app.add_option("--maps", maps, "map files (default: generate coarse ones)")->delimiter(',');
  app.add_option("--resolution", resolution, "surface sample spacing (m)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const auto robot = afford::robot::Robot::load(std::string(AFFORD_ROBOT_MODELS_DIR) +
                                                "/armar4_like/armar4_like.yaml");
  if (maps.empty()) {
    std::vector<reach::GenerationOptions> o;
    for (const char* eef : {"right_hand", "left_hand", "right_foot"})
      o.push_back(reach::coarse_options(eef));
    maps = reach::generate_maps(robot, o, fmt::format("/tmp/afford-aff-bench-{}-", ::getpid()));
  }
  const auto store =
      std::make_shared<reach::MapStore>(maps, robot.model.name(), robot.model.urdf_hash());
  aff::HypothesisOptions ho;
  ho.surface_resolution_m = resolution;
  const aff::HypothesisGenerator gen(aff::RuleSet::load(aff::default_rules_path()),
                                     robot.description, store, ho);
  fmt::print(
      "| scene | primitives | hypotheses | reachable | surface points | median (ms) | p95 (ms) "
      "|\n| --- | --- | --- | --- | --- | --- | --- |\n");
  const std::vector<std::pair<std::string, Eigen::Vector2d>> scenes = {
      {"staircase", {0.55, -0.05}}, {"table", {0.55, 0.0}}, {"swing-door", {0.9, 0.0}}};
  for (const auto& [name, xy] : scenes) {
    const auto scene =
        afford::sim::Scene::load(std::string(AFFORD_SCENES_DIR) + "/" + name + ".yaml");
    const afford::sim::RayCaster rc(scene);
    const auto& cam = scene.camera("robot_head");
    const auto cloud = afford::perception::to_cloud(afford::sim::Camera().render(rc, cam.X_WC, 3));
    afford::perception::Segmenter seg;
    const auto prims =
        seg.segment(cloud, afford::perception::up_in_camera(scene, cam.X_WC)).primitives;
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.translation() = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    const Eigen::Isometry3d X_SC = X_WS.inverse() * cam.X_WC;
    std::vector<double> t;
    std::vector<aff::Hypothesis> hs;
    for (int k = 0; k < repeat; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      hs = gen.generate(prims, X_SC);
      t.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    int reachable = 0, points = 0;
    for (const auto& h : hs) {
      reachable += h.reachable;
      points += h.surface_points;
    }
    fmt::print(
        "| {} | {} | {} | {} | {} | {:.2f} | {:.2f} |\n", name, prims.size(), hs.size(), reachable,
        points, t[t.size() / 2],
        t[std::min(t.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(t.size())))]);
  }
  for (const auto& f : maps) {
    if (f.rfind("/tmp/afford-aff-bench-", 0) == 0) std::remove(f.c_str());
  }
  return 0;
}
