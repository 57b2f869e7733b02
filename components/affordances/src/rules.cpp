#include <afford/affordances/rules.hpp>

#include <cmath>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <afford/core/data_dir.hpp>
#include <afford/core/yaml_checks.hpp>
#include <afford/robot/description.hpp>

namespace afford::affordances {

namespace {

namespace y = afford::yaml;
using perception::PrimitiveType;

Range range(const std::string& f, const YAML::Node& n, const std::string& what) {
  if (!n.IsSequence() || n.size() != 2)
    y::fail<RulesError>(f, n, fmt::format("{} must be [min, max]", what));
  Range r;
  for (int i = 0; i < 2; ++i) {
    double v;
    if (!YAML::convert<double>::decode(n[i], v) || std::isnan(v)) {
      y::fail<RulesError>(f, n, fmt::format("{} must be two numbers (.inf for no bound)", what));
    }
    (i == 0 ? r.min : r.max) = v;
  }
  if (r.min < 0) y::fail<RulesError>(f, n, fmt::format("{}: min {} must be >= 0", what, r.min));
  if (r.min > r.max)
    y::fail<RulesError>(f, n, fmt::format("{}: [{}, {}] is empty (min > max)", what, r.min, r.max));
  return r;
}

Rule parse_rule(const std::string& f, const YAML::Node& n) {
  y::check_keys<RulesError>(f, n,
                            {"affordance", "surface", "normal", "area_m2", "radius_m", "length_m",
                             "end_effectors", "eef_axis", "along"},
                            "a rule");
  Rule r;
  r.source = fmt::format("{}:{}", f, n.Mark().line + 1);
  r.affordance = y::str<RulesError>(f, n["affordance"], "affordance");
  const auto surface = y::str<RulesError>(f, n["surface"], "surface");
  if (surface == "planar") {
    r.surface = PrimitiveType::plane;
  } else if (surface == "curved") {
    r.surface = PrimitiveType::cylinder;
  } else {
    y::fail<RulesError>(f, n["surface"],
                        fmt::format("surface '{}' is not planar or curved", surface));
  }
  const bool planar = r.surface == PrimitiveType::plane;
  for (const char* k : planar ? std::vector<const char*>{"radius_m", "length_m"}
                              : std::vector<const char*>{"normal", "area_m2"}) {
    if (n[k])
      y::fail<RulesError>(f, n[k], fmt::format("'{}' is no condition of a {} surface", k, surface));
  }
  if (n["normal"]) {
    const auto v = y::str<RulesError>(f, n["normal"], "normal");
    if (v == "up") {
      r.normal = Rule::Normal::up;
    } else if (v == "horizontal") {
      r.normal = Rule::Normal::horizontal;
    } else if (v == "any") {
      r.normal = Rule::Normal::any;
    } else {
      y::fail<RulesError>(f, n["normal"],
                          fmt::format("normal '{}' is not up, horizontal or any", v));
    }
  }
  if (n["area_m2"]) r.area_m2 = range(f, n["area_m2"], "area_m2");
  if (n["radius_m"]) r.radius_m = range(f, n["radius_m"], "radius_m");
  if (n["length_m"]) r.length_m = range(f, n["length_m"], "length_m");
  const YAML::Node e = n["end_effectors"];
  if (!e || !e.IsSequence() || e.size() == 0) {
    y::fail<RulesError>(f, e ? e : n,
                        "end_effectors must be a list of kinds (hand, foot) or end-effector names");
  }
  for (const auto& x : e) r.end_effectors.push_back(y::str<RulesError>(f, x, "end effector"));
  const auto axis = y::str<RulesError>(f, n["eef_axis"], "eef_axis");
  if (axis != "x" && axis != "y" && axis != "z")
    y::fail<RulesError>(f, n["eef_axis"], "eef_axis must be x, y or z");
  r.eef_axis = axis[0] - 'x';
  const auto along = y::str<RulesError>(f, n["along"], "along");
  if (along == "normal") {
    r.along = Rule::Along::normal;
  } else if (along == "axis") {
    r.along = Rule::Along::axis;
  } else {
    y::fail<RulesError>(f, n["along"], fmt::format("along '{}' is not normal or axis", along));
  }
  if (planar != (r.along == Rule::Along::normal)) {
    y::fail<RulesError>(
        f, n["along"],
        planar ? "a planar rule aligns with the normal" : "a curved rule aligns with the axis");
  }
  return r;
}

}  // namespace

std::string default_rules_path() {
  return afford::data_file("components/affordances/rules/table1.yaml");
}
std::string default_robot_path() {
  return robot::bundled_robot_path();
}

RuleSet RuleSet::load(const std::string& path) {
  return parse(y::read_text<RulesError>(path, "rules file"), path);
}

RuleSet RuleSet::parse(const std::string& yaml_text, const std::string& f) {
  const YAML::Node root = y::parse_text<RulesError>(yaml_text, f);
  y::check_keys<RulesError>(f, root, {"tolerance_deg", "rules"}, "the rules file");
  RuleSet s;
  if (root["tolerance_deg"]) {
    s.tolerance_deg = y::number<RulesError>(f, root["tolerance_deg"], "tolerance_deg");
    if (s.tolerance_deg <= 0 || s.tolerance_deg >= 45) {
      y::fail<RulesError>(f, root["tolerance_deg"], "tolerance_deg must be in (0, 45) degrees");
    }
  }
  const YAML::Node rules = root["rules"];
  if (!rules || !rules.IsSequence() || rules.size() == 0)
    y::fail<RulesError>(f, root, "the file needs a list 'rules'");
  for (const auto& n : rules) s.rules.push_back(parse_rule(f, n));
  return s;
}

bool RuleSet::matches(const Rule& r, const perception::Primitive& p) const {
  if (p.type != r.surface) return false;
  if (p.type == PrimitiveType::plane) {
    // angle_to_up_deg: the normal's angle to up as perceived (IMU gravity), 0 for a floor.
    if (r.normal == Rule::Normal::up && p.angle_to_up_deg > tolerance_deg) return false;
    if (r.normal == Rule::Normal::horizontal && std::abs(p.angle_to_up_deg - 90.0) > tolerance_deg)
      return false;
    return r.area_m2.contains(p.area_m2);
  }
  return r.radius_m.contains(p.radius_m) && r.length_m.contains(p.length_m);
}

}  // namespace afford::affordances
