#include <afford/viewer/robot_page.hpp>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace afford::viewer {
namespace {

using Json = nlohmann::ordered_json;

Json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation();
  const Eigen::Quaterniond q(X.rotation());
  return {{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
          {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

}  // namespace

std::string anchor_end_effector(const robot::RobotDescription& d) {
  std::string first_foot;
  for (const auto& e : d.end_effectors) {
    if (e.name == "left_foot") return e.name;
    if (e.kind == robot::EndEffector::Kind::foot && first_foot.empty()) first_foot = e.name;
  }
  if (!first_foot.empty()) return first_foot;
  return d.end_effectors.empty() ? "" : d.end_effectors.front().name;
}

std::string robot_page_json(const robot::Robot& robot, const std::string& urdf_text) {
  Json ees = Json::object();
  for (const auto& e : robot.description.end_effectors)
    ees[e.name] = {{"link", robot.model.links().at(static_cast<std::size_t>(e.link)).name},
                   {"X_LE", pose_json(e.X_LE)}};
  return Json{{"name", robot.description.robot_name},
              {"urdf", urdf_text},
              {"anchor", anchor_end_effector(robot.description)},
              {"end_effectors", ees}}
      .dump();
}

}  // namespace afford::viewer
