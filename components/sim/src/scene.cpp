#include <afford/sim/scene.hpp>

#include <cmath>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <afford/core/geometry.hpp>
#include <afford/core/yaml_checks.hpp>

namespace afford::sim {

namespace {

namespace y = afford::yaml;
constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d rpy(const Eigen::Vector3d& rpy_rad) {
  return afford::rpy_to_matrix(rpy_rad.x(), rpy_rad.y(), rpy_rad.z());
}

double positive(const std::string& file, const YAML::Node& n, const std::string& what) {
  const double v = y::number<SceneError>(file, n, what);
  if (v <= 0.0) y::fail<SceneError>(file, n, fmt::format("{} must be > 0 (got {})", what, v));
  return v;
}

Physics parse_physics(const std::string& file, const YAML::Node& n) {
  y::check_keys<SceneError>(
      file, n, {"kind", "stiffness", "max_travel", "mass_kg", "hinge_point", "hinge_axis"},
      "physics");
  Physics p;
  const auto kind = y::str<SceneError>(file, n["kind"], "physics.kind");
  if (kind == "fixed") {
    p.kind = Physics::Kind::fixed;
  } else if (kind == "movable") {
    p.kind = Physics::Kind::movable;
  } else if (kind == "hinge") {
    p.kind = Physics::Kind::hinge;
  } else {
    y::fail<SceneError>(file, n["kind"],
                        fmt::format("physics.kind '{}' is not fixed, movable or hinge", kind));
  }
  if (p.kind == Physics::Kind::fixed) {
    for (const char* k : {"stiffness", "max_travel", "hinge_point", "hinge_axis"}) {
      if (n[k])
        y::fail<SceneError>(file, n[k],
                            fmt::format("physics.{} makes no sense for a fixed object", k));
    }
  }
  if (n["stiffness"]) {
    p.stiffness = y::number<SceneError>(file, n["stiffness"], "physics.stiffness");
    if (p.stiffness < 0)
      y::fail<SceneError>(file, n["stiffness"], "physics.stiffness must be >= 0");
  }
  if (n["max_travel"]) {
    p.max_travel = y::number<SceneError>(file, n["max_travel"], "physics.max_travel");
    if (p.max_travel < 0)
      y::fail<SceneError>(file, n["max_travel"], "physics.max_travel must be >= 0");
  }
  if (n["mass_kg"]) p.mass_kg = y::number<SceneError>(file, n["mass_kg"], "physics.mass_kg");
  if (p.kind == Physics::Kind::hinge) {
    if (!n["hinge_point"] || !n["hinge_axis"]) {
      y::fail<SceneError>(file, n, "a hinge needs hinge_point and hinge_axis (object frame)");
    }
    p.hinge_point_O = y::vec3<SceneError>(file, n["hinge_point"], "physics.hinge_point");
    const Eigen::Vector3d a = y::vec3<SceneError>(file, n["hinge_axis"], "physics.hinge_axis");
    if (a.norm() < 1e-9)
      y::fail<SceneError>(file, n["hinge_axis"], "physics.hinge_axis must not be zero");
    p.hinge_axis_O = a.normalized();
  } else if (n["hinge_point"] || n["hinge_axis"]) {
    y::fail<SceneError>(file, n, "hinge_point/hinge_axis are only for physics.kind hinge");
  }
  return p;
}

Object parse_object(const std::string& file, const YAML::Node& n) {
  y::check_keys<SceneError>(
      file, n, {"name", "shape", "size", "radius", "length", "position", "rpy_deg", "physics"},
      "an object");
  Object o;
  o.line = n.Mark().line + 1;
  o.name = y::str<SceneError>(file, n["name"], "object name");
  const auto shape = y::str<SceneError>(file, n["shape"], "shape of '" + o.name + "'");
  const auto need = [&](const char* key, bool wanted) {
    if (wanted && !n[key])
      y::fail<SceneError>(file, n, fmt::format("{} '{}' needs '{}'", shape, o.name, key));
    if (!wanted && n[key])
      y::fail<SceneError>(file, n[key], fmt::format("a {} has no '{}'", shape, key));
  };
  if (shape == "box" || shape == "plane") {
    o.shape = shape == "box" ? Shape::box : Shape::plane;
    need("size", true);
    need("radius", false);
    need("length", false);
    const YAML::Node s = n["size"];
    if (o.shape == Shape::plane && s.IsSequence() && s.size() == 2) {
      o.size = Eigen::Vector3d(positive(file, s[0], "size x"), positive(file, s[1], "size y"), 0.0);
    } else {
      o.size = y::vec3<SceneError>(file, s, "size");
      for (int i = 0; i < (o.shape == Shape::box ? 3 : 2); ++i) {
        if (o.size[i] <= 0)
          y::fail<SceneError>(file, s, fmt::format("size of '{}' must be > 0", o.name));
      }
      if (o.shape == Shape::plane) o.size.z() = 0.0;
    }
  } else if (shape == "cylinder") {
    o.shape = Shape::cylinder;
    need("size", false);
    need("radius", true);
    need("length", true);
    o.radius = positive(file, n["radius"], "radius");
    o.length = positive(file, n["length"], "length");
  } else {
    y::fail<SceneError>(file, n["shape"],
                        fmt::format("shape '{}' is not box, cylinder or plane", shape));
  }
  if (!n["position"])
    y::fail<SceneError>(file, n, fmt::format("object '{}' needs a position", o.name));
  o.X_WO.translation() = y::vec3<SceneError>(file, n["position"], "position");
  if (n["rpy_deg"])
    o.X_WO.linear() = rpy(y::vec3<SceneError>(file, n["rpy_deg"], "rpy_deg") * kDeg);
  if (n["physics"]) o.physics = parse_physics(file, n["physics"]);
  return o;
}

}  // namespace

const char* to_string(Shape s) {
  switch (s) {
    case Shape::box:
      return "box";
    case Shape::cylinder:
      return "cylinder";
    case Shape::plane:
      return "plane";
  }
  return "?";
}

const char* to_string(Physics::Kind k) {
  switch (k) {
    case Physics::Kind::fixed:
      return "fixed";
    case Physics::Kind::movable:
      return "movable";
    case Physics::Kind::hinge:
      return "hinge";
  }
  return "?";
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& p_WC, const Eigen::Vector3d& p_WT) {
  try {
    return afford::look_at(p_WC, p_WT);
  } catch (const std::invalid_argument& e) {
    throw SceneError(e.what());
  }
}

Scene Scene::load(const std::string& path) {
  return parse(y::read_text<SceneError>(path, "scene"), path);
}

Scene Scene::parse(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = y::parse_text<SceneError>(yaml_text, source);
  const std::string& f = source;
  y::check_keys<SceneError>(f, root, {"name", "description", "gravity", "objects", "cameras"},
                            "the scene");
  Scene s;
  s.source = source;
  s.name = y::str<SceneError>(f, root["name"], "scene name");
  if (root["description"])
    s.description = y::str<SceneError>(f, root["description"], "description");
  if (root["gravity"]) {
    s.gravity_W = y::vec3<SceneError>(f, root["gravity"], "gravity");
    if (s.gravity_W.norm() < 1e-6)
      y::fail<SceneError>(f, root["gravity"], "gravity must not be zero");
  }
  const YAML::Node objs = root["objects"];
  if (!objs || !objs.IsSequence() || objs.size() == 0)
    y::fail<SceneError>(f, root, "the scene needs a list 'objects'");
  std::set<std::string> names;
  for (const auto& n : objs) {
    Object o = parse_object(f, n);
    if (!names.insert(o.name).second)
      y::fail<SceneError>(f, n, fmt::format("duplicate object name '{}'", o.name));
    s.objects.push_back(std::move(o));
  }
  if (const YAML::Node cams = root["cameras"]) {
    if (!cams.IsSequence()) y::fail<SceneError>(f, cams, "cameras must be a list");
    std::set<std::string> cam_names;
    for (const auto& c : cams) {
      y::check_keys<SceneError>(f, c, {"name", "position", "look_at"}, "a camera");
      CameraView v;
      v.name = y::str<SceneError>(f, c["name"], "camera name");
      if (!cam_names.insert(v.name).second)
        y::fail<SceneError>(f, c, fmt::format("duplicate camera '{}'", v.name));
      if (!c["position"] || !c["look_at"])
        y::fail<SceneError>(f, c, "a camera needs position and look_at");
      try {
        v.X_WC = look_at(y::vec3<SceneError>(f, c["position"], "camera position"),
                         y::vec3<SceneError>(f, c["look_at"], "camera look_at"));
      } catch (const SceneError& e) {
        if (std::string(e.what()).rfind("look_at", 0) == 0) y::fail<SceneError>(f, c, e.what());
        throw;
      }
      s.cameras.push_back(v);
    }
  }
  return s;
}

const Object& Scene::object(const std::string& n) const {
  for (const auto& o : objects) {
    if (o.name == n) return o;
  }
  throw SceneError(fmt::format("scene '{}' has no object '{}'", name, n));
}

const CameraView& Scene::camera(const std::string& n) const {
  std::string known;
  for (const auto& c : cameras) {
    if (c.name == n) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw SceneError(fmt::format("scene '{}' has no camera '{}' (it has: {})", name, n,
                               known.empty() ? "none" : known));
}

}  // namespace afford::sim
