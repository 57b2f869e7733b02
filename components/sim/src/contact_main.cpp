// afford-sim-contact: the contact of the robot's hand with the scene. Reads the robot state
// (afford/robot/state), puts the contact probe at an end effector's TCP, and publishes the wrench
// the wrist sensor would measure (sensor frame = the TCP frame moved by sensor_offset) on
// afford/sim/ft/applied_wrench, which afford-ft-sim (source=topic) turns into CAN frames.
#include <mutex>

#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/sim/contact.hpp>

namespace {

namespace sim = afford::sim;

class SimContact final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto scene_file = p.declare<std::string>(
        "scene", "", "scene file", {.custom = [](const std::string& s) {
          return s.empty() ? std::string("give a scene file") : std::string();
        }});
    eef_ = p.declare<std::string>("end_effector", "right_hand",
                                  "the hand that touches (its TCP is the contact point)");
    const auto offset = p.declare<std::vector<double>>(
        "sensor_offset", {0.0, 0.0, 0.0},
        "the sensor's origin in the TCP frame (m): the wrench's reference point", {.sizes = {3}});
    sim::ContactParams cp;
    cp.contact_stiffness_n_per_m =
        p.declare<double>("contact_stiffness", cp.contact_stiffness_n_per_m,
                          "hand-surface contact stiffness (N/m)", {.min = 1});
    cp.probe_radius_m = p.declare<double>("probe_radius", cp.probe_radius_m,
                                          "contact probe radius (m)", {.min = 0});
    frame_id_ = p.declare<std::string>("frame_id", "ft_sensor", "frame of the wrench");
    const auto out_topic =
        p.declare<std::string>("wrench_topic", "afford/sim/ft/applied_wrench", "wrench out");
    try {
      scene_ = std::make_unique<sim::Scene>(sim::Scene::load(scene_file));
    } catch (const sim::SceneError& e) {
      throw afford::ParameterError(e.what());
    }
    contact_ = std::make_unique<sim::ContactSim>(*scene_, cp);
    p_ES_ = Eigen::Vector3d(offset[0], offset[1], offset[2]);
    pub_ = ctx.node().publish<afford::msg::WrenchStamped>(out_topic, afford::Qos::sensor(10));
    sub_ = ctx.node().subscribe<afford::msg::RobotState>(
        "afford/robot/state", [this](const afford::msg::RobotState& s) { on_state(s); },
        afford::Qos::sensor(10));
    AFFORD_LOG_INFO("contact of {} with '{}' ({} objects), {:.0f} N/m", eef_, scene_->name,
                    scene_->objects.size(), cp.contact_stiffness_n_per_m);
  }

 private:
  void on_state(const afford::msg::RobotState& s) {
    const afford::msg::EndEffectorPose* e = nullptr;
    for (const auto& x : s.end_effectors())
      if (x.name() == eef_) e = &x;
    if (!e) {
      if (!warned_) AFFORD_LOG_WARN("the robot state has no end effector '{}'", eef_);
      warned_ = true;
      return;
    }
    const Eigen::Isometry3d X_WE = afford::msg::from_msg(e->X_WE());
    Eigen::Isometry3d X_WS = X_WE;
    X_WS.translation() = X_WE * p_ES_;
    const sim::Contact c = contact_->at(X_WE.translation());
    if (c.touching != touching_ || c.object != object_) {
      if (c.touching)
        AFFORD_LOG_INFO("contact with '{}'", c.object);
      else
        AFFORD_LOG_INFO("contact with '{}' released", object_);
      touching_ = c.touching;
      object_ = c.object;
    }
    const auto w = sim::ContactSim::wrench_at_sensor(c, X_WS);
    afford::msg::WrenchStamped m;
    m.header() = s.header();
    m.header().frame_id(frame_id_);
    m.wrench(afford::msg::wrench_to_msg(w));
    pub_.publish(m);
  }

  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::ContactSim> contact_;
  std::string eef_, frame_id_, object_;
  Eigen::Vector3d p_ES_ = Eigen::Vector3d::Zero();
  bool touching_ = false, warned_ = false;
  afford::Publisher<afford::msg::WrenchStamped> pub_;
  afford::Subscription sub_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-sim-contact",
      "Contact of the robot's hand with the scene: the wrench at the wrist sensor",
      [] { return std::make_unique<SimContact>(); });
}
