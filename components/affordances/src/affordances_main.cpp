// afford-affordances: turns every Primitives message into AffordanceHypotheses (Table 1 rules,
// Eq. 5/6 on the reachability maps, best poses, TSRs). X_SC, the sensor in the stance frame, is
// the one a message carries (afford-perception's, from the robot's state at the cloud's stamp, for
// a camera on the robot), else the fixed camera pose of the parameters (a camera not on the robot).
#include <chrono>
#include <numbers>

#include <afford/affordances/hypotheses.hpp>
#include <afford/affordances/messages.hpp>
#include <afford/core/component.hpp>
#include <afford/core/geometry.hpp>
#include <afford/core/log.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/perception/messages.hpp>

namespace {

namespace aff = afford::affordances;

class Affordances final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto robot_file =
        p.declare<std::string>("robot", aff::default_robot_path(), "robot description YAML");
    const auto rules_file = p.declare<std::string>("rules", aff::default_rules_path(),
                                                   "affordance rules YAML (Table 1)");
    const auto maps = p.declare<std::vector<std::string>>(
        "maps", {}, "reachability map files (stability, fused) of the end effectors");
    aff::HypothesisOptions o;
    o.surface_resolution_m =
        p.declare<double>("surface_resolution_m", o.surface_resolution_m,
                          "spacing of Eq. 5's surface samples (m)", {.min = 0.005, .max = 1});
    o.sigma =
        p.declare<double>("sigma", o.sigma, "Eq. 6 stability threshold", {.min = 0, .max = 1});
    o.best_k = p.declare<int>("best_k", o.best_k,
                              "best end-effector poses per primitive and end effector (Sec. 3.3)",
                              {.min = 0, .max = 1000});
    o.min_pose_distance_m =
        p.declare<double>("min_pose_distance_m", o.min_pose_distance_m,
                          "the best poses of a primitive at least this far apart (m, Sec. 3.3)",
                          {.min = 0, .max = 5});
    // A camera not on the robot: its pose in the stance frame, for primitives that carry none.
    const auto cam_p = p.declare<std::vector<double>>(
        "camera_position_m", {0.05, 0.0, 1.55},
        "fixed camera position in the stance frame (m; primitives without a robot pose)",
        {.sizes = {3}});
    const auto cam_t = p.declare<std::vector<double>>(
        "camera_look_at_m", {1.0, 0.0, 0.9},
        "point the fixed camera looks at, stance frame (m; primitives without a robot pose)",
        {.sizes = {3}});
    const auto in_topic =
        p.declare<std::string>("primitives_topic", "afford/perception/primitives", "input topic");
    const auto out_topic =
        p.declare<std::string>("hypotheses_topic", "afford/affordances/hypotheses", "output topic");
    try {
      X_SC_ = afford::look_at({cam_p[0], cam_p[1], cam_p[2]}, {cam_t[0], cam_t[1], cam_t[2]});
      const auto robot = afford::robot::Robot::load(robot_file);
      std::shared_ptr<const afford::reachability::MapStore> store;
      if (!maps.empty())
        store = std::make_shared<afford::reachability::MapStore>(maps, robot.model.name(),
                                                                 robot.model.urdf_hash());
      gen_ = std::make_unique<aff::HypothesisGenerator>(aff::RuleSet::load(rules_file),
                                                        robot.description, store, o);
      if (maps.empty())
        AFFORD_LOG_WARN("no reachability maps given: every hypothesis is unreachable");
    } catch (const std::invalid_argument& e) {
      throw afford::ParameterError(e.what());
    } catch (const aff::RulesError& e) {
      throw afford::ParameterError(e.what());
    } catch (const afford::robot::ModelError& e) {
      throw afford::ParameterError(e.what());
    } catch (const afford::reachability::MapError& e) {
      throw afford::ParameterError(e.what());
    }
    pub_ =
        ctx.node().publish<afford::msg::AffordanceHypotheses>(out_topic, afford::Qos::events(50));
    sub_ = ctx.node().subscribe<afford::msg::Primitives>(
        in_topic, [this, &ctx](const afford::msg::Primitives& m) { on_primitives(ctx, m); },
        afford::Qos::events(50));
    AFFORD_LOG_INFO("'{}' -> '{}' with {} rules and {} map(s)", in_topic, out_topic,
                    gen_->rules().rules.size(), maps.size());
  }

 private:
  void on_primitives(afford::ComponentContext& ctx, const afford::msg::Primitives& m) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const auto pose = afford::perception::robot_pose_from_msg(m);
      const Eigen::Isometry3d X_SC = pose ? pose->X_SC : X_SC_;
      const auto hs = gen_->generate(afford::perception::from_msg(m), X_SC);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const auto out = aff::to_msg(hs, m.header(), X_SC, ms);
      pub_.publish(out);
      if (frames_++ % 100 == 0) {
        AFFORD_LOG_INFO("frame {}: {} hypotheses, {} reachable, {:.1f} ms", m.header().seq(),
                        hs.size(), out.reachable_count(), ms);
      }
    } catch (const afford::perception::InputError& e) {
      AFFORD_LOG_WARN("primitives of frame {} skipped: {}", m.header().seq(), e.what());
      ctx.report_error(e.what());
    }
  }

  Eigen::Isometry3d X_SC_ = Eigen::Isometry3d::Identity();  // the fixed camera's
  std::unique_ptr<aff::HypothesisGenerator> gen_;
  uint64_t frames_ = 0;
  afford::Publisher<afford::msg::AffordanceHypotheses> pub_;
  afford::Subscription sub_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-affordances",
      "Affordance hypotheses (Table 1) and their stable reachability (Eq. 5/6) from primitives",
      [] { return std::make_unique<Affordances>(); });
}
