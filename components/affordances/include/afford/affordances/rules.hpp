#pragma once
// Table 1 of the paper as data: rules that turn primitives into affordance hypotheses. A rules file
// (YAML, components/affordances/rules/table1.yaml is the default; docs/affordances.md has the
// format and the reasoning behind every constant):
//
//   tolerance_deg: 15                       # the "points into the same direction" of Table 1's
//   footnote rules:
//     - affordance: support
//       surface: planar                     # planar | curved
//       normal: up                          # planes: up | horizontal | any (relative to gravity)
//       area_m2: [0.03, .inf]               # planes: hull area range
//       end_effectors: [hand, foot]         # kinds (hand, foot) or end-effector names
//       eef_axis: z                         # the TCP axis (Fig. 7) along ...
//       along: normal                       # ... the plane normal, or the cylinder axis (curved)
//     - affordance: hold
//       surface: curved
//       radius_m: [0.015, 0.035]            # curved: radius range
//       length_m: [0.3, .inf]               # curved: length range
//       end_effectors: [hand]
//       eef_axis: y
//       along: axis
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <afford/perception/segmentation.hpp>

namespace afford::affordances {

class RulesError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The shipped Table 1 rules (rules/table1.yaml) and the bundled robot's description: the defaults
/// of afford-affordances and `afford perceive --affordances`.
std::string default_rules_path();
std::string default_robot_path();

struct Range {
  double min = 0.0;
  double max = std::numeric_limits<double>::infinity();
  bool contains(double x) const { return x >= min && x <= max; }
};

struct Rule {
  std::string affordance;
  perception::PrimitiveType surface = perception::PrimitiveType::plane;
  enum class Normal { any, up, horizontal } normal = Normal::any;  ///< planes, relative to gravity
  Range area_m2;                                                   ///< planes
  Range radius_m;                                                  ///< curved
  Range length_m;                                                  ///< curved
  std::vector<std::string> end_effectors;  ///< kinds ("hand", "foot") or names
  int eef_axis = 2;                        ///< 0 x, 1 y, 2 z of the TCP (Fig. 7)
  enum class Along { normal, axis } along = Along::normal;
  std::string source;  ///< "file:line" of the rule
};

struct RuleSet {
  double tolerance_deg = 15.0;  ///< of "up" / "horizontal"
  std::vector<Rule> rules;

  /// Reads a rules file; throws RulesError naming the file and line of the first problem (unknown
  /// key or value, a range with min > max or negative, a condition that does not fit the surface).
  static RuleSet load(const std::string& path);
  static RuleSet parse(const std::string& yaml_text, const std::string& source);
  /// Whether a primitive satisfies a rule's surface type and conditions.
  bool matches(const Rule& rule, const perception::Primitive& p) const;
};

}  // namespace afford::affordances
