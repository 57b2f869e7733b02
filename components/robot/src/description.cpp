#include <afford/robot/description.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <afford/core/data_dir.hpp>
#include <afford/core/yaml_checks.hpp>

namespace afford::robot {

struct RobotDescription::Raw {
  struct Eef {
    std::string name, kind, link;
    int line;
    Eigen::Isometry3d X_LE;
    std::vector<Eigen::Vector3d> contacts;
  };
  std::vector<Eef> eefs;
  std::vector<std::pair<std::string, std::pair<double, int>>> rest;  // joint, (value, line)
  std::vector<std::pair<std::string, std::pair<std::vector<std::string>, int>>> groups;
  std::vector<std::pair<std::pair<std::string, std::string>, int>> allowed;
};

namespace {

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& what) {
  yaml::fail<ModelError>(file, n, what);
}
void check_keys(const std::string& file, const YAML::Node& map,
                const std::set<std::string>& allowed, const std::string& where) {
  yaml::check_keys<ModelError>(file, map, allowed, where);
}
Eigen::Vector3d vec3(const std::string& file, const YAML::Node& n, const std::string& what) {
  return yaml::vec3<ModelError>(file, n, what);
}
std::string str(const std::string& file, const YAML::Node& n, const std::string& what) {
  return yaml::str<ModelError>(file, n, what);
}

}  // namespace

namespace {

using Raw = RobotDescription::Raw;

// One entry of end_effectors: kind, link, the TCP in the link's frame, the contact points.
Raw::Eef parse_eef(const std::string& path, const YAML::const_iterator::value_type& kv) {
  Raw::Eef e;
  e.name = kv.first.as<std::string>();
  e.line = kv.first.Mark().line + 1;
  const auto& n = kv.second;
  const std::string where = fmt::format("end effector '{}'", e.name);
  check_keys(path, n, {"kind", "link", "tcp", "contacts"}, where);
  e.kind = str(path, n["kind"], where + " kind");
  if (e.kind != "hand" && e.kind != "foot")
    fail(path, n["kind"], where + ": kind must be hand or foot");
  e.link = str(path, n["link"], where + " link");
  e.X_LE.setIdentity();
  if (const auto tcp = n["tcp"]) {
    check_keys(path, tcp, {"xyz", "rpy"}, where + " tcp");
    if (tcp["xyz"]) e.X_LE.translation() = vec3(path, tcp["xyz"], where + " tcp xyz");
    if (tcp["rpy"]) {
      const Eigen::Vector3d rpy = vec3(path, tcp["rpy"], where + " tcp rpy");
      // URDF's convention: fixed axes x (roll), y (pitch), z (yaw): R = Rz * Ry * Rx.
      e.X_LE.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
    }
  }
  if (const auto c = n["contacts"]) {
    if (!c.IsSequence()) fail(path, c, where + ": contacts must be a list of [x, y, z]");
    for (const auto& p : c) e.contacts.push_back(vec3(path, p, where + " contact"));
  }
  if (e.kind == "foot" && e.contacts.size() < 3) {
    fail(path, kv.first, where + ": a foot needs at least 3 sole contact points");
  }
  return e;
}

void parse_rest(const std::string& path, const YAML::Node& root, Raw& raw) {
  if (const auto rest = root["rest_posture"]) {
    if (!rest.IsMap()) fail(path, rest, "rest_posture must be a map of joint: radians");
    for (const auto& kv : rest) {
      double v;
      if (!YAML::convert<double>::decode(kv.second, v) || !std::isfinite(v)) {
        fail(path, kv.second,
             fmt::format("rest_posture '{}' must be a finite number (radians)",
                         kv.first.as<std::string>()));
      }
      raw.rest.push_back({kv.first.as<std::string>(), {v, kv.first.Mark().line + 1}});
    }
  }
}

void parse_groups(const std::string& path, const YAML::Node& root, Raw& raw) {
  if (const auto groups = root["groups"]) {
    if (!groups.IsMap()) fail(path, groups, "groups must be a map of name: [joints]");
    for (const auto& kv : groups) {
      if (!kv.second.IsSequence()) fail(path, kv.second, "a group is a list of joint names");
      std::vector<std::string> joints;
      for (const auto& j : kv.second) joints.push_back(str(path, j, "a joint name"));
      raw.groups.push_back({kv.first.as<std::string>(), {joints, kv.first.Mark().line + 1}});
    }
  }
}

void parse_self_collision(const std::string& path, const YAML::Node& root, Raw& raw) {
  if (const auto sc = root["self_collision"]) {
    check_keys(path, sc, {"allowed_pairs"}, "self_collision");
    if (const auto pairs = sc["allowed_pairs"]) {
      if (!pairs.IsSequence()) fail(path, pairs, "allowed_pairs must be a list of [link, link]");
      for (const auto& p : pairs) {
        if (!p.IsSequence() || p.size() != 2) fail(path, p, "an allowed pair is [link, link]");
        raw.allowed.push_back(
            {{str(path, p[0], "link"), str(path, p[1], "link")}, p.Mark().line + 1});
      }
    }
  }
}

}  // namespace

RobotDescription RobotDescription::load(const std::string& path) {
  const YAML::Node root = yaml::load_file<ModelError>(path, "robot description");
  RobotDescription d;
  d.source = path;
  auto raw = std::make_shared<Raw>();
  check_keys(path, root,
             {"robot", "urdf", "end_effectors", "rest_posture", "groups", "self_collision"},
             "the robot description");
  if (!root["robot"]) fail(path, root, "missing key 'robot' (the URDF's robot name)");
  d.robot_name = str(path, root["robot"], "robot");
  if (root["urdf"]) {
    const std::filesystem::path u = str(path, root["urdf"], "urdf");
    d.urdf_path =
        u.is_absolute() ? u.string() : (std::filesystem::path(path).parent_path() / u).string();
  }
  if (const auto eefs = root["end_effectors"]) {
    if (!eefs.IsMap())
      fail(path, eefs, "end_effectors must be a map of name: {kind, link, tcp, contacts}");
    for (const auto& kv : eefs) raw->eefs.push_back(parse_eef(path, kv));
  }
  parse_rest(path, root, *raw);
  parse_groups(path, root, *raw);
  parse_self_collision(path, root, *raw);
  d.raw = raw;
  return d;
}

void RobotDescription::bind(const RobotModel& model) {
  const auto at = [&](int line, const std::string& what) {
    return ModelError(fmt::format("{}:{}: {} (robot '{}' from {})", source, line, what,
                                  model.name(), model.source()));
  };
  if (robot_name != model.name()) {
    throw at(1, fmt::format("the description is for robot '{}', the URDF is '{}'", robot_name,
                            model.name()));
  }
  end_effectors.clear();
  for (const auto& e : raw->eefs) {
    EndEffector eef;
    eef.name = e.name;
    eef.kind = e.kind == "foot" ? EndEffector::Kind::foot : EndEffector::Kind::hand;
    const auto link = model.find_link(e.link);
    if (!link)
      throw at(e.line, fmt::format("end effector '{}': the URDF has no link '{}'", e.name, e.link));
    eef.link = *link;
    eef.X_LE = e.X_LE;
    eef.contacts_E = e.contacts;
    end_effectors.push_back(std::move(eef));
  }
  // Rest posture: named joints, the others at 0 clamped into their limits.
  rest_posture = Eigen::VectorXd::Zero(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const auto& l = model.limits()[static_cast<std::size_t>(i)];
    rest_posture[i] = std::clamp(0.0, l.lower, l.upper);
  }
  for (const auto& [joint, vl] : raw->rest) {
    const auto& [value, line] = vl;
    int j = -1;
    try {
      j = model.joint_index(joint);
    } catch (const ModelError&) {
      throw at(line, fmt::format("rest_posture: the URDF has no independent joint '{}'", joint));
    }
    const auto& l = model.limits()[static_cast<std::size_t>(j)];
    if (value < l.lower - 1e-9 || value > l.upper + 1e-9) {
      throw at(line, fmt::format("rest_posture: {} = {} is outside the joint's limits [{}, {}]",
                                 joint, value, l.lower, l.upper));
    }
    rest_posture[j] = value;
  }
  groups.clear();
  for (const auto& [name, jl] : raw->groups) {
    std::vector<int> idx;
    for (const auto& joint : jl.first) {
      try {
        idx.push_back(model.joint_index(joint));
      } catch (const ModelError&) {
        throw at(jl.second,
                 fmt::format("group '{}': the URDF has no independent joint '{}'", name, joint));
      }
    }
    groups[name] = idx;
  }
  allowed_collision_pairs.clear();
  for (const auto& [pair, line] : raw->allowed) {
    const auto a = model.find_link(pair.first), b = model.find_link(pair.second);
    if (!a || !b) {
      throw at(line, fmt::format("self_collision: the URDF has no link '{}'",
                                 a ? pair.second : pair.first));
    }
    allowed_collision_pairs.emplace_back(*a, *b);
  }
}

const EndEffector& RobotDescription::end_effector(const std::string& name) const {
  for (const auto& e : end_effectors) {
    if (e.name == name) return e;
  }
  std::vector<std::string> names;
  for (const auto& e : end_effectors) names.push_back(e.name);
  throw ModelError(fmt::format("{}: no end effector '{}' (the description has: {})", source, name,
                               names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
}

std::string bundled_robot_path() {
  return afford::data_file("components/robot/models/armar4_like/armar4_like.yaml");
}

Robot Robot::load(const std::string& description_path) {
  auto d = RobotDescription::load(description_path);
  if (d.urdf_path.empty()) {
    throw ModelError(fmt::format("{}: no 'urdf' key: give the URDF file", description_path));
  }
  return load(d.urdf_path, description_path);
}

Robot Robot::load(const std::string& urdf_path, const std::string& description_path) {
  Robot r{RobotModel::from_urdf_file(urdf_path), RobotDescription::load(description_path)};
  r.description.urdf_path = urdf_path;
  r.description.bind(r.model);
  return r;
}

}  // namespace afford::robot
