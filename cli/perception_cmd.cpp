// afford perceive FILE: the perception pipeline offline; afford sim render|info: the scene
// simulator.
#include "perception_cmd.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/affordances/hypotheses.hpp>
#include <afford/affordances/messages.hpp>
#include <afford/affordances/projection.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/geometry.hpp>
#include <afford/core/json_introspection.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/perception/gravity.hpp>
#include <afford/perception/io.hpp>
#include <afford/perception/messages.hpp>
#include <afford/perception/params.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/perception/sim_view.hpp>
#include <afford/reachability/slice.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/raycast.hpp>
#include <afford/sim/scene.hpp>

#include "guarded.hpp"
#include "validators.hpp"

namespace afford::cli {
namespace {

namespace per = afford::perception;
namespace sim = afford::sim;
namespace aff = afford::affordances;

struct PerceiveOptions {
  std::string file, params;
  std::vector<std::string> sets;
  std::string gravity;  // x,y,z or auto
  bool json = false, timing = false;
  // --affordances
  bool affordances = false;
  std::string robot = aff::default_robot_path(), rules = aff::default_rules_path();
  std::vector<std::string> maps;
  std::vector<double> camera_position{0.05, 0.0, 1.55}, camera_look_at{1.0, 0.0, 0.9};
  double sigma = aff::HypothesisOptions{}.sigma;
  // --project: Figs. 8d / 9
  std::string project, project_eef = "right_hand";
  bool normalize = false;
};

// Figs. 8d / 9: the end effector's best map (fused M*S first) projected onto the primitives.
void write_projection(const PerceiveOptions& o, const per::Cloud& cloud,
                      const per::SegmentationResult& r, const std::vector<aff::Hypothesis>& hs,
                      const afford::reachability::MapStore* store, const Eigen::Isometry3d& X_SC) {
  const auto* e = store ? store->find(o.project_eef, "") : nullptr;
  if (!e)
    throw std::invalid_argument(
        fmt::format("--project: no map of '{}' among --maps", o.project_eef));
  const auto img = aff::project_quality(cloud, r, hs, *e->map, o.project_eef, X_SC);
  afford::reachability::SliceImage png;
  png.width = static_cast<int>(img.width);
  png.height = static_cast<int>(img.height);
  png.rgb = aff::render(img, o.normalize);
  afford::reachability::write_png(o.project, png);
  const auto rated =
      std::count_if(img.quality.begin(), img.quality.end(), [](float q) { return q >= 0; });
  fmt::print(
      "wrote {}: the {} map of {} ({}) on {} pixels of its hypotheses' primitives, {} best "
      "poses marked{}\n",
      o.project, to_string(e->map->header().kind), o.project_eef, e->file, rated,
      img.best_pixels.size(), o.normalize ? ", qualities scaled to [0, 1]" : "");
}

void print_hypotheses(const std::vector<aff::Hypothesis>& hs) {
  int reachable = 0;
  for (const auto& h : hs) reachable += h.reachable ? 1 : 0;
  fmt::print("H: {} hypotheses, H_R: {} reachable\n", hs.size(), reachable);
  for (const auto& h : hs) {
    fmt::print(
        "  h{:<3} primitive #{:<3} {:<8} {:<11} {:<10} best stability {:.2f}  {} poses  ({})\n",
        h.id, h.primitive, h.affordance, h.end_effector, h.reachable ? "REACHABLE" : "-",
        h.best_stability, h.best.size(), h.maps);
  }
}

// --gravity x,y,z: "up" is against it.
Eigen::Vector3d up_from_gravity(const std::string& arg) {
  std::vector<std::string> text;
  for (size_t start = 0;;) {
    const size_t comma = arg.find(',', start);
    text.push_back(arg.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (text.size() != 3) throw std::invalid_argument("--gravity takes x,y,z or auto");
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    const std::string& t = text[static_cast<size_t>(k)];
    char* end = nullptr;
    g[k] = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0')
      throw std::invalid_argument(fmt::format("--gravity: '{}' is not a number", t));
  }
  // stableNorm: the plain norm of (1e308, 1e308, 0) overflows, and "up" came out (0, 0, 0).
  if (!g.allFinite() || !(g.stableNorm() > 1e-9)) {
    throw per::InputError(
        fmt::format("gravity ({}, {}, {}) is zero or not finite", g[0], g[1], g[2]));
  }
  return -g.stableNormalized();
}

// "Up" in the file's frame: from --gravity, from the scene (auto), or the optical frame's -y; what
// was assumed goes to stderr, since a wrong guess turns the floor into a wall.
Eigen::Vector3d up_for(const PerceiveOptions& o, const per::Cloud& cloud,
                       const per::SegmentationParams& sp) {
  const bool automatic = o.gravity == "auto";
  if (!o.gravity.empty() && !automatic) return up_from_gravity(o.gravity);
  if (!automatic) {
    fmt::print(stderr,
               "{}: no --gravity given (the file has no IMU data): gravity taken as 0,1,0, the "
               "optical frame of an upright camera (y down); --gravity auto estimates it\n",
               o.file);
    return Eigen::Vector3d(0, -1, 0);
  }
  const per::UpEstimate e = per::estimate_up(cloud, sp);
  if (!e.from_scene) {
    fmt::print(stderr,
               "{}: --gravity auto: no support surface (a floor or table top holding 5 % of the "
               "points) faces the camera within {:.0f} deg of its -y: gravity taken as 0,1,0 (an "
               "upright camera's y); give --gravity\n",
               o.file, per::kMaxCameraTiltDeg);
    return e.up_S;
  }
  fmt::print(stderr,
             "{}: --gravity auto: gravity taken as {:.3f},{:.3f},{:.3f}: against the normal of {} "
             "parallel support plane(s) ({:.2f} m2, {} points), {:.1f} deg from the optical y\n",
             o.file, -e.up_S.x(), -e.up_S.y(), -e.up_S.z(), e.planes, e.area_m2, e.inliers,
             e.tilt_deg);
  return e.up_S;
}

void print_human(const per::SegmentationResult& r, const per::Cloud& c, bool timing) {
  fmt::print("{} points ({} x {}), {} valid; {} primitives in {:.1f} ms\n", r.input_points, c.width,
             c.height, r.valid_points, r.primitives.size(), r.timing.total);
  for (const auto& p : r.primitives) {
    if (p.type == per::PrimitiveType::plane) {
      fmt::print(
          "  #{:<3} plane    {:<15} n=({:+.3f}, {:+.3f}, {:+.3f}) d={:+.3f} m  area {:.3f} m2  "
          "extent {:.2f} x {:.2f} m"
          "  up-angle {:.1f} deg  {} pts  rms {:.1f} mm\n",
          p.id, per::to_string(p.gravity), p.normal_S.x(), p.normal_S.y(), p.normal_S.z(),
          p.offset_m, p.area_m2, p.extent_m.x(), p.extent_m.y(), p.angle_to_up_deg, p.inliers,
          p.rms_m * 1e3);
    } else {
      fmt::print(
          "  #{:<3} cylinder {:<15} r={:.3f} m  length {:.2f} m  axis=({:+.3f}, {:+.3f}, {:+.3f}) "
          "through "
          "({:+.3f}, {:+.3f}, {:+.3f})  up-angle {:.1f} deg  arc {:.0f} deg  {} pts  rms {:.1f} "
          "mm\n",
          p.id, per::to_string(p.gravity), p.radius_m, p.length_m, p.axis_S.x(), p.axis_S.y(),
          p.axis_S.z(), p.axis_point_S.x(), p.axis_point_S.y(), p.axis_point_S.z(),
          p.angle_to_up_deg, p.arc_deg, p.inliers, p.rms_m * 1e3);
    }
  }
  if (timing) {
    const auto& t = r.timing;
    fmt::print(
        "timing (ms): prepare {:.1f}, cells {:.1f}, grow {:.1f}, refine {:.1f}, hulls {:.1f}, "
        "cylinders {:.1f}\n",
        t.prepare, t.cells, t.grow, t.refine, t.hulls, t.cylinders);
  }
}

int perceive(const PerceiveOptions& o) {
  Parameters params = Parameters::load(o.params, o.sets);
  const per::SegmentationParams sp = per::declare_segmentation_params(params);
  params.check_unknown();
  const per::Cloud cloud = per::load_cloud(o.file);
  const Eigen::Vector3d up = up_for(o, cloud, sp);
  per::Segmenter seg(sp);
  const auto r = seg.segment(cloud, up);
  std::vector<aff::Hypothesis> hs;
  Eigen::Isometry3d X_SC = Eigen::Isometry3d::Identity();
  if (o.affordances) {
    if (o.camera_position.size() != 3 || o.camera_look_at.size() != 3) {
      throw std::invalid_argument("--camera-position and --camera-look-at take x,y,z");
    }
    X_SC = afford::look_at({o.camera_position[0], o.camera_position[1], o.camera_position[2]},
                           {o.camera_look_at[0], o.camera_look_at[1], o.camera_look_at[2]});
    const auto robot = afford::robot::Robot::load(o.robot);
    std::shared_ptr<const afford::reachability::MapStore> store;
    if (!o.maps.empty())
      store = std::make_shared<afford::reachability::MapStore>(o.maps, robot.model.name(),
                                                               robot.model.urdf_hash());
    aff::HypothesisOptions ho;
    ho.sigma = o.sigma;
    const aff::HypothesisGenerator gen(aff::RuleSet::load(o.rules), robot.description, store, ho);
    hs = gen.generate(r.primitives, X_SC);
    if (!o.project.empty()) write_projection(o, cloud, r, hs, store.get(), X_SC);
  } else if (!o.project.empty()) {
    throw std::invalid_argument("--project needs --affordances and --maps");
  }
  msg::Header h;
  h.frame_id(cloud.frame_id);
  if (o.json) {
    nlohmann::ordered_json j;
    to_json_value(j, per::to_msg(r, h, up), JsonOptions{0u});
    if (o.affordances) {
      nlohmann::ordered_json a;
      to_json_value(a, aff::to_msg(hs, h, X_SC, 0.0), JsonOptions{0u});
      j = nlohmann::ordered_json{{"primitives", j}, {"hypotheses", a}};
    }
    std::cout << j.dump() << "\n";
  } else {
    print_human(r, cloud, o.timing);
    if (o.affordances) print_hypotheses(hs);
  }
  return kExitOk;
}

struct RenderOptions {
  std::string scene, camera, out;
  uint64_t seed = 1;
  bool no_noise = false;
};

int render(const RenderOptions& o) {
  const sim::Scene scene = sim::Scene::load(o.scene);
  const sim::RayCaster caster(scene);
  sim::DepthNoise noise;
  noise.enabled = !o.no_noise;
  const sim::Camera cam({}, noise);
  const auto frame = cam.render(caster, scene.camera(o.camera).X_WC, o.seed);
  per::save_pcd(per::to_cloud(frame), o.out);
  const Eigen::Vector3d g_C = scene.camera(o.camera).X_WC.linear().transpose() * scene.gravity_W;
  fmt::print("wrote {} ({} x {}); gravity in the camera frame: {:.4f},{:.4f},{:.4f}\n", o.out,
             frame.width, frame.height, g_C.x(), g_C.y(), g_C.z());
  return kExitOk;
}

int info(const std::string& file) {
  const sim::Scene s = sim::Scene::load(file);
  fmt::print("scene {}: {}\n", s.name, s.description);
  for (const auto& o : s.objects) {
    const Eigen::Vector3d& p = o.X_WO.translation();
    fmt::print("  {:<16} {:<8} at ({:.3f}, {:.3f}, {:.3f})  {}\n", o.name, sim::to_string(o.shape),
               p.x(), p.y(), p.z(), sim::to_string(o.physics.kind));
  }
  for (const auto& c : s.cameras) {
    const Eigen::Vector3d& p = c.X_WC.translation();
    fmt::print("  camera {:<12} at ({:.2f}, {:.2f}, {:.2f})\n", c.name, p.x(), p.y(), p.z());
  }
  return kExitOk;
}

}  // namespace

void add_perception_commands(CLI::App& app, int& rc) {
  auto po = std::make_shared<PerceiveOptions>();
  auto* pc = app.add_subcommand("perceive",
                                "segment a point cloud file (PCD/PLY) into planes and cylinders");
  pc->add_option("file", po->file, "point cloud file")->required();
  pc->add_option("--gravity", po->gravity,
                 "gravity in the file's frame x,y,z, or auto: from the scene's support surfaces "
                 "(default 0,1,0: an upright camera's optical frame)")
      ->type_name("X,Y,Z|auto");
  pc->add_option("--params", po->params, "YAML file of segmentation.* parameters");
  pc->add_option("--set", po->sets, "override a parameter: segmentation.key=value");
  pc->add_flag("--json", po->json, "print the Primitives message as JSON");
  pc->add_flag("--timing", po->timing, "print the time of each stage");
  pc->add_flag("--affordances", po->affordances,
               "also print the affordance hypotheses H and H_R (Table 1, Eq. 4-6)");
  pc->add_option("--robot", po->robot, "robot description YAML (--affordances)")
      ->capture_default_str();
  pc->add_option("--rules", po->rules, "affordance rules YAML (--affordances)")
      ->capture_default_str();
  pc->add_option("--maps", po->maps, "reachability map files (--affordances)")->delimiter(',');
  pc->add_option("--camera-position", po->camera_position, "camera in the stance frame x,y,z (m)")
      ->delimiter(',')
      ->expected(3);
  pc->add_option("--camera-look-at", po->camera_look_at,
                 "point the camera looks at, stance frame x,y,z (m)")
      ->delimiter(',')
      ->expected(3);
  pc->add_option("--sigma", po->sigma, "Eq. 6 stability threshold")
      ->check(finite_range(0, 1))
      ->capture_default_str();
  pc->add_option("--project", po->project,
                 "PNG: the map's quality on the primitives as the camera saw them, best poses "
                 "marked (Figs. 8d, 9; --affordances)");
  pc->add_option("--project-eef", po->project_eef, "end effector of --project")
      ->capture_default_str();
  pc->add_flag("--normalize", po->normalize, "--project: qualities scaled to [0, 1] (Fig. 4)");
  pc->callback([po, &rc] {
    rc = guarded<per::InputError, ParameterError, aff::RulesError, afford::robot::ModelError,
                 afford::reachability::MapError>("afford perceive", [&] { return perceive(*po); });
  });

  auto* simc = app.add_subcommand("sim", "scene simulator");
  simc->require_subcommand(1);
  auto ro = std::make_shared<RenderOptions>();
  auto* rd =
      simc->add_subcommand("render", "render a scene's camera view to a PCD (organized, 640x480)");
  rd->add_option("scene", ro->scene, "scene file")->required()->check(CLI::ExistingFile);
  rd->add_option("--camera", ro->camera, "camera view of the scene")->required();
  rd->add_option("-o,--out", ro->out, "PCD to write")->required();
  rd->add_option("--seed", ro->seed, "noise seed")->check(kCount)->capture_default_str();
  rd->add_flag("--no-noise", ro->no_noise, "exact depth, no missing returns");
  rd->callback([ro, &rc] {
    rc =
        guarded<sim::SceneError, per::InputError>("afford sim render", [&] { return render(*ro); });
  });
  auto scene_file = std::make_shared<std::string>();
  auto* in = simc->add_subcommand("info", "list a scene's objects and cameras");
  in->add_option("scene", *scene_file, "scene file")->required()->check(CLI::ExistingFile);
  in->callback([scene_file, &rc] {
    rc = guarded<sim::SceneError>("afford sim info", [&] { return info(*scene_file); });
  });
}

}  // namespace afford::cli
