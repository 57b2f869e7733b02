// afford robot info|fk: what users and other tools check robot models with.
#include "robot_cmd.hpp"

#include "guarded.hpp"

#include <cstdio>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/core/exit_codes.hpp>
#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/stability.hpp>

namespace afford::cli {
namespace {

using namespace afford::robot;

struct Options {
  std::string urdf, description, frame, root;
  std::vector<std::string> q;
  bool json = false;
};

// A model and, if given, its description (which then names the feet for the support polygon).
struct Loaded {
  RobotModel model;
  std::optional<RobotDescription> description;
};

Loaded load(const Options& o) {
  if (!o.description.empty()) {
    Robot r = Robot::load(o.urdf, o.description);
    return {std::move(r.model), std::move(r.description)};
  }
  return {RobotModel::from_urdf_file(o.urdf), std::nullopt};
}

Eigen::VectorXd posture(const Loaded& l) {
  return l.description ? l.description->rest_posture : Eigen::VectorXd(l.model.neutral());
}

// Support polygon of every foot of the description at the current FK, and the stability index.
struct Support {
  SupportPolygon polygon;
  double index = 0;
  bool available = false;
};

Support support(const Loaded& l, RobotData& d, const Eigen::Vector3d& com) {
  Support s;
  if (!l.description) return s;
  std::vector<Eigen::Vector3d> pts;
  for (const auto& e : l.description->end_effectors) {
    if (e.kind != EndEffector::Kind::foot) continue;
    const Eigen::Isometry3d X_WE = frame_pose(l.model, d, e.link) * e.X_LE;
    for (const auto& c : e.contacts_E) pts.push_back(X_WE * c);
  }
  if (pts.empty()) return s;
  s.polygon = support_polygon(pts);
  s.index = stability_index(s.polygon, com.head<2>());
  s.available = true;
  return s;
}

nlohmann::ordered_json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond qt(X.linear());
  return {{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_xyzw", {qt.x(), qt.y(), qt.z(), qt.w()}},
          {"rotation",
           {{X.linear()(0, 0), X.linear()(0, 1), X.linear()(0, 2)},
            {X.linear()(1, 0), X.linear()(1, 1), X.linear()(1, 2)},
            {X.linear()(2, 0), X.linear()(2, 1), X.linear()(2, 2)}}}};
}

// The root: a frame name, or a foot of the description standing at the world origin.
Root make_root(const Loaded& l, const std::string& name) {
  if (name.empty()) return Root{};
  if (l.description) {
    for (const auto& e : l.description->end_effectors) {
      if (e.name == name) {
        // The TCP (not the link) is put at the world origin.
        return Root{e.link, e.X_LE.inverse()};
      }
    }
  }
  return Root{l.model.link_index(name), Eigen::Isometry3d::Identity()};
}

void print_info_json(const Loaded& l, const Eigen::Vector3d& com, const Support& s) {
  const auto& m = l.model;
  nlohmann::ordered_json j;
  j["name"] = m.name();
  j["urdf"] = m.source();
  j["dof"] = m.dof();
  j["links"] = m.num_links();
  j["total_mass_kg"] = m.total_mass();
  auto& joints = j["joints"] = nlohmann::ordered_json::array();
  for (int i = 0; i < m.dof(); ++i) {
    const auto& lim = m.limits()[static_cast<std::size_t>(i)];
    joints.push_back(
        {{"name", m.joint_names()[static_cast<std::size_t>(i)]},
         {"lower", std::isfinite(lim.lower) ? nlohmann::ordered_json(lim.lower) : nullptr},
         {"upper", std::isfinite(lim.upper) ? nlohmann::ordered_json(lim.upper) : nullptr},
         {"velocity",
          std::isfinite(lim.velocity) ? nlohmann::ordered_json(lim.velocity) : nullptr}});
  }
  if (l.description) {
    auto& eefs = j["end_effectors"] = nlohmann::ordered_json::array();
    for (const auto& e : l.description->end_effectors) {
      eefs.push_back({{"name", e.name},
                      {"kind", e.kind == EndEffector::Kind::foot ? "foot" : "hand"},
                      {"link", m.links()[static_cast<std::size_t>(e.link)].name}});
    }
  }
  j["com_at_rest"] = {com.x(), com.y(), com.z()};
  if (s.available) {
    auto& v = j["support_polygon"]["vertices"] = nlohmann::ordered_json::array();
    for (const auto& p : s.polygon.vertices) v.push_back({p.x(), p.y()});
    j["support_polygon"]["area_m2"] = s.polygon.area;
    j["stability_index_at_rest"] = s.index;
  }
  std::cout << j.dump(2) << "\n";
}

void print_info_text(const Loaded& l, const Eigen::Vector3d& com, const Support& s) {
  const auto& m = l.model;
  std::cout << fmt::format("robot {} ({})\n  {} DOF, {} links, total mass {:.3f} kg\n", m.name(),
                           m.source(), m.dof(), m.num_links(), m.total_mass());
  std::cout << fmt::format("  {:<24} {:>10} {:>10} {:>10}\n", "joint", "lower", "upper", "vel");
  for (int i = 0; i < m.dof(); ++i) {
    const auto& lim = m.limits()[static_cast<std::size_t>(i)];
    std::cout << fmt::format("  {:<24} {:>10.4f} {:>10.4f} {:>10.3f}\n",
                             m.joint_names()[static_cast<std::size_t>(i)], lim.lower, lim.upper,
                             lim.velocity);
  }
  if (l.description) {
    std::cout << "  end effectors:\n";
    for (const auto& e : l.description->end_effectors) {
      std::cout << fmt::format("    {:<12} {:<5} on {}\n", e.name,
                               e.kind == EndEffector::Kind::foot ? "foot" : "hand",
                               m.links()[static_cast<std::size_t>(e.link)].name);
    }
  }
  std::cout << fmt::format("  at the rest posture{}: CoM ({:.4f}, {:.4f}, {:.4f}) m\n",
                           l.description ? " (first foot's sole at the origin)" : "", com.x(),
                           com.y(), com.z());
  if (s.available) {
    std::cout << fmt::format("  support polygon: {} vertices, {:.4f} m^2; stability index {:.3f}\n",
                             s.polygon.vertices.size(), s.polygon.area, s.index);
    for (const auto& p : s.polygon.vertices)
      std::cout << fmt::format("    ({:.4f}, {:.4f})\n", p.x(), p.y());
  } else {
    std::cout << "  support polygon: give --description with the feet's contact points\n";
  }
}

int info(const Options& o) {
  const Loaded l = load(o);
  const auto& m = l.model;
  RobotData d(m);
  const Eigen::VectorXd q = posture(l);
  Root root;
  if (l.description) {
    for (const auto& e : l.description->end_effectors) {
      if (e.kind == EndEffector::Kind::foot) {
        root = Root{e.link, e.X_LE.inverse()};
        break;
      }
    }
  }
  forward_kinematics(m, d, q, root);
  const Eigen::Vector3d com = center_of_mass(m, d);
  const Support s = support(l, d, com);
  if (o.json)
    print_info_json(l, com, s);
  else
    print_info_text(l, com, s);
  return kExitOk;
}

int fk(const Options& o) {
  const Loaded l = load(o);
  const auto& m = l.model;
  Eigen::VectorXd q = posture(l);
  try {
    for (const auto& w : set_joint_values(m, q, o.q))
      std::fprintf(stderr, "warning: %s\n", w.c_str());
  } catch (const ModelError& e) {
    throw ModelError(std::string("--q ") + e.what());
  }
  RobotData d(m);
  const Root root = make_root(l, o.root);
  forward_kinematics(m, d, q, root);
  int frame = -1;
  Eigen::Isometry3d X_LE = Eigen::Isometry3d::Identity();
  if (l.description) {
    for (const auto& e : l.description->end_effectors) {
      if (e.name == o.frame) {
        frame = e.link;
        X_LE = e.X_LE;
      }
    }
  }
  if (frame < 0) frame = m.link_index(o.frame);
  const Eigen::Isometry3d X_WF = frame_pose(l.model, d, frame) * X_LE;
  const Eigen::Vector3d com = center_of_mass(m, d);
  const Support s = support(l, d, com);
  const std::string root_name = o.root.empty() ? m.links()[0].name : o.root;
  if (o.json) {
    nlohmann::ordered_json j;
    j["frame"] = o.frame;
    j["root"] = root_name;
    j["pose"] = pose_json(X_WF);
    j["com"] = {com.x(), com.y(), com.z()};
    j["stability_index"] = s.available ? nlohmann::ordered_json(s.index) : nullptr;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  const Eigen::Quaterniond qt(X_WF.linear());
  std::cout << fmt::format("pose of {} with {} fixed at the origin:\n", o.frame, root_name);
  std::cout << fmt::format("  position   ({:.6f}, {:.6f}, {:.6f}) m\n", X_WF.translation().x(),
                           X_WF.translation().y(), X_WF.translation().z());
  std::cout << fmt::format("  quaternion (x {:.6f}, y {:.6f}, z {:.6f}, w {:.6f})\n", qt.x(),
                           qt.y(), qt.z(), qt.w());
  std::cout << fmt::format("centre of mass ({:.6f}, {:.6f}, {:.6f}) m\n", com.x(), com.y(),
                           com.z());
  if (s.available) {
    std::cout << fmt::format("stability index {:.4f} (support polygon of {} vertices)\n", s.index,
                             s.polygon.vertices.size());
  }
  return kExitOk;
}

int guarded(const std::function<int()>& f) {
  return cli::guarded<ModelError>("afford robot", f);
}

}  // namespace

void add_robot_commands(CLI::App& app, int& rc) {
  auto* robot = app.add_subcommand("robot", "inspect robot models (URDF + description)");
  robot->require_subcommand(1);
  auto o = std::make_shared<Options>();
  auto* i =
      robot->add_subcommand("info", "DOF, joints and limits, mass, end effectors, support polygon");
  i->add_option("urdf", o->urdf, "URDF file")->required()->check(CLI::ExistingFile);
  i->add_option("-d,--description", o->description, "robot description YAML")
      ->check(CLI::ExistingFile);
  i->add_flag("--json", o->json, "JSON output");
  i->callback([o, &rc] { rc = guarded([&] { return info(*o); }); });

  auto* f =
      robot->add_subcommand("fk", "pose of a frame, CoM and stability index for a configuration");
  f->add_option("urdf", o->urdf, "URDF file")->required()->check(CLI::ExistingFile);
  f->add_option("-d,--description", o->description, "robot description YAML")
      ->check(CLI::ExistingFile);
  f->add_option("--q", o->q, "joint value NAME=VALUE (rad or m), repeatable; others: rest posture");
  f->add_option("--frame", o->frame, "link or end effector whose pose to print")->required();
  f->add_option("--root", o->root,
                "link or end effector fixed at the world origin (default: URDF root)");
  f->add_flag("--json", o->json, "JSON output");
  f->callback([o, &rc] { rc = guarded([&] { return fk(*o); }); });
}

}  // namespace afford::cli
