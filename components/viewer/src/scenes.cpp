#include <afford/viewer/scenes.hpp>

#include <nlohmann/json.hpp>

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
// Outline width of a plane (m): visible from a few metres, thinner than a handrail.
constexpr double kOutlineThickness_m = 0.01;
// foxglove.LinePrimitive's type LINE_LOOP; foxglove.SceneEntityDeletion's type ALL.
constexpr int kLineLoop = 1;
constexpr int kDeleteAll = 1;

Json stamp(const msg::Primitives& frame) {
  return {{"sec", frame.header().stamp().sec()}, {"nsec", frame.header().stamp().nanosec()}};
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
  Json e{{"timestamp", stamp(frame)},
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
                         {"cylinders", {{"type", "array"}, {"items", cylinder}}}}}};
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
  Json out{{"deletions", {{{"timestamp", stamp(frame)}, {"type", kDeleteAll}, {"id", ""}}}},
           {"entities", Json::array()}};
  for (const auto& p : frame.primitives()) out["entities"].push_back(entity(frame, p));
  return out.dump();
}

}  // namespace afford::viewer
