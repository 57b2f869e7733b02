#include <afford/viewer/scenes.hpp>

#include <cmath>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <afford/msg/eigen_conversions.hpp>

namespace afford::viewer {
namespace {

using Json = nlohmann::ordered_json;

struct Rgba {
  double r, g, b, a;
};
// Table 1's affordances by colour: support (up-facing planes), lean (vertical planes), grasp
// (cylinders); other surfaces grey. Opaque outlines, translucent solids.
constexpr Rgba kSupportColor{0.20, 0.75, 0.30, 1.0};
constexpr Rgba kLeanColor{0.20, 0.45, 0.95, 1.0};
constexpr Rgba kGraspColor{1.00, 0.55, 0.10, 0.6};
constexpr Rgba kOtherColor{0.60, 0.60, 0.60, 1.0};
constexpr Rgba kHoldColor{0.70, 0.30, 0.90, 1.0};
// An end-effector pose's arrow (m): a hand's length, thin enough not to hide the surface.
constexpr double kPoseArrowLength_m = 0.15;
constexpr double kPoseArrowShaft_m = 0.01;
constexpr double kPoseArrowHead_m = 0.04;
// Outline width of a plane (m): visible from a few metres, thinner than a handrail.
constexpr double kOutlineThickness_m = 0.01;
// foxglove.LinePrimitive's type LINE_LOOP; foxglove.SceneEntityDeletion's type ALL.
constexpr int kLineLoop = 1;
constexpr int kDeleteAll = 1;

Json stamp(const msg::Header& h) {
  return {{"sec", h.stamp().sec()}, {"nsec", h.stamp().nanosec()}};
}

Json color(const Rgba& c) {
  return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}};
}

Json pose(const msg::Pose& p) {
  return {{"position", {{"x", p.position().x()}, {"y", p.position().y()}, {"z", p.position().z()}}},
          {"orientation",
           {{"x", p.orientation().x()},
            {"y", p.orientation().y()},
            {"z", p.orientation().z()},
            {"w", p.orientation().w()}}}};
}

Rgba plane_color(const msg::Primitive& p) {
  if (p.gravity_relation() == msg::GRAVITY_HORIZONTAL_UP) return kSupportColor;
  if (p.gravity_relation() == msg::GRAVITY_VERTICAL) return kLeanColor;
  return kOtherColor;
}

Json entity(const msg::Primitives& frame, const msg::Primitive& p) {
  Json e{{"timestamp", stamp(frame.header())},
         {"frame_id", frame.header().frame_id()},
         {"id", "primitive-" + std::to_string(p.id())},
         {"lifetime", {{"sec", 0}, {"nsec", 0}}},
         {"frame_locked", false},
         {"metadata", Json::array()},
         {"lines", Json::array()},
         {"cylinders", Json::array()}};
  const bool plane = p.type() == msg::PRIMITIVE_PLANE;
  e["metadata"].push_back({{"key", "type"}, {"value", plane ? "plane" : "cylinder"}});
  if (plane) {
    Json points = Json::array();
    for (const auto& q : p.hull()) points.push_back({{"x", q.x()}, {"y", q.y()}, {"z", 0.0}});
    e["lines"].push_back({{"type", kLineLoop},
                          {"pose", pose(p.pose())},
                          {"thickness", kOutlineThickness_m},
                          {"scale_invariant", false},
                          {"points", points},
                          {"color", color(plane_color(p))},
                          {"colors", Json::array()},
                          {"indices", Json::array()}});
  } else {
    e["cylinders"].push_back(
        {{"pose", pose(p.pose())},
         {"size", {{"x", 2 * p.radius()}, {"y", 2 * p.radius()}, {"z", p.length()}}},
         {"bottom_scale", 1.0},
         {"top_scale", 1.0},
         {"color", color(kGraspColor)}});
  }
  return e;
}

Rgba affordance_color(const std::string& affordance) {
  if (affordance == "support") return kSupportColor;
  if (affordance == "lean") return kLeanColor;
  if (affordance == "grasp") return {kGraspColor.r, kGraspColor.g, kGraspColor.b, 1.0};
  if (affordance == "hold") return kHoldColor;
  return kOtherColor;
}

// foxglove.ArrowPrimitive points along its pose's x. The TCP's z points out of the surface into the
// end effector (Fig. 7): the arrow starts kPoseArrowLength_m up that axis and ends at the TCP,
// pointing where the palm or sole presses (+90 deg about y turns x onto -z).
msg::Pose arrow_pose(const msg::Pose& X_SE) {
  const Eigen::Isometry3d X = msg::from_msg(X_SE);
  Eigen::Isometry3d X_arrow = X * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());
  X_arrow.translation() = X * Eigen::Vector3d(0, 0, kPoseArrowLength_m);
  return msg::to_msg(X_arrow);
}

Json hypothesis_entity(const msg::AffordanceHypotheses& frame, const msg::AffordanceHypothesis& h) {
  Json meta = Json::array();
  for (const auto& [k, v] : {std::pair<std::string, std::string>{"affordance", h.affordance()},
                             {"end_effector", h.end_effector()},
                             {"stability", std::to_string(h.best_stability())}})
    meta.push_back({{"key", k}, {"value", v}});
  return {{"timestamp", stamp(frame.header())},
          {"frame_id", frame.stance_frame()},
          {"id", "hypothesis-" + std::to_string(h.id())},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false},
          {"metadata", meta},
          {"arrows",
           {{{"pose", pose(arrow_pose(h.best_poses().front()))},
             {"shaft_length", kPoseArrowLength_m - kPoseArrowHead_m},
             {"shaft_diameter", kPoseArrowShaft_m},
             {"head_length", kPoseArrowHead_m},
             {"head_diameter", 2.5 * kPoseArrowShaft_m},
             {"color", color(affordance_color(h.affordance()))}}}}};
}

}  // namespace

const FoxgloveSchema& scene_update_schema() {
  static const FoxgloveSchema s{
      "foxglove.SceneUpdate", [] {
        const Json number{{"type", "number"}};
        const Json vec3{{"type", "object"},
                        {"properties", {{"x", number}, {"y", number}, {"z", number}}}};
        const Json quat{
            {"type", "object"},
            {"properties", {{"x", number}, {"y", number}, {"z", number}, {"w", number}}}};
        const Json pose_s{{"type", "object"},
                          {"properties", {{"position", vec3}, {"orientation", quat}}}};
        const Json rgba{
            {"type", "object"},
            {"properties", {{"r", number}, {"g", number}, {"b", number}, {"a", number}}}};
        const Json time{{"type", "object"}, {"properties", {{"sec", number}, {"nsec", number}}}};
        const Json line{{"type", "object"},
                        {"properties",
                         {{"type", number},
                          {"pose", pose_s},
                          {"thickness", number},
                          {"scale_invariant", {{"type", "boolean"}}},
                          {"points", {{"type", "array"}, {"items", vec3}}},
                          {"color", rgba}}}};
        const Json cylinder{{"type", "object"},
                            {"properties",
                             {{"pose", pose_s},
                              {"size", vec3},
                              {"bottom_scale", number},
                              {"top_scale", number},
                              {"color", rgba}}}};
        const Json arrow{{"type", "object"},
                         {"properties",
                          {{"pose", pose_s},
                           {"shaft_length", number},
                           {"shaft_diameter", number},
                           {"head_length", number},
                           {"head_diameter", number},
                           {"color", rgba}}}};
        const Json text{{"type", "string"}};
        const Json key_value{{"type", "object"}, {"properties", {{"key", text}, {"value", text}}}};
        const Json ent{{"type", "object"},
                       {"properties",
                        {{"timestamp", time},
                         {"frame_id", {{"type", "string"}}},
                         {"id", {{"type", "string"}}},
                         {"lifetime", time},
                         {"frame_locked", {{"type", "boolean"}}},
                         {"metadata", {{"type", "array"}, {"items", key_value}}},
                         {"lines", {{"type", "array"}, {"items", line}}},
                         {"cylinders", {{"type", "array"}, {"items", cylinder}}},
                         {"arrows", {{"type", "array"}, {"items", arrow}}}}}};
        const Json deletion{
            {"type", "object"},
            {"properties", {{"timestamp", time}, {"type", number}, {"id", {{"type", "string"}}}}}};
        return Json{{"title", "foxglove.SceneUpdate"},
                    {"type", "object"},
                    {"properties",
                     {{"deletions", {{"type", "array"}, {"items", deletion}}},
                      {"entities", {{"type", "array"}, {"items", ent}}}}}}
            .dump();
      }()};
  return s;
}

std::string scene_update_json(const msg::Primitives& frame) {
  // The last frame's primitives go; this frame's replace them.
  Json out{
      {"deletions", {{{"timestamp", stamp(frame.header())}, {"type", kDeleteAll}, {"id", ""}}}},
      {"entities", Json::array()}};
  for (const auto& p : frame.primitives()) out["entities"].push_back(entity(frame, p));
  return out.dump();
}

std::string scene_update_json(const msg::AffordanceHypotheses& frame) {
  Json out{
      {"deletions", {{{"timestamp", stamp(frame.header())}, {"type", kDeleteAll}, {"id", ""}}}},
      {"entities", Json::array()}};
  for (const auto& h : frame.hypotheses())
    if (h.reachable() && !h.best_poses().empty())
      out["entities"].push_back(hypothesis_entity(frame, h));
  return out.dump();
}

}  // namespace afford::viewer
