// afford-ik: the whole-body IK as a DDS service ("afford/ik/solve"): targets (TSRs, e.g. of
// affordance hypotheses) in, a statically stable configuration with its residuals out.
#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/ik/ik.hpp>
#include <afford/ik/messages.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/ik_traits.hpp>
#include <afford/robot/description.hpp>

namespace {

using afford::msg::IkReply;
using afford::msg::IkRequest;
namespace ik = afford::ik;

class IkService final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto robot_file = p.declare<std::string>("robot", afford::robot::bundled_robot_path(),
                                                   "robot description YAML");
    const auto service = p.declare<std::string>("service", "afford/ik/solve", "service name");
    max_budget_s_ =
        p.declare<double>("max_time_budget", max_budget_s_,
                          "the most time a request may ask for (s): it holds a handler thread",
                          {.min = 0.01, .max = 3600});
    const int threads =
        p.declare<int>("threads", 1, "requests solved at once", {.min = 1, .max = 16});
    ik::Options o;
    o.stance_width_m = p.declare<double>(
        "stance_width_m", 0.0, "distance of the soles (m; 0: as at rest, as the maps)", {.min = 0});
    const auto clock = p.declare<std::string>(
        "budget_clock", "cpu",
        "what a request's time budget counts: cpu (the solver thread's CPU time: the same answer "
        "on a loaded PC, later) or wall (elapsed time)",
        {.custom = [](const std::string& v) {
          return v == "cpu" || v == "wall" ? std::string() : std::string("give cpu or wall");
        }});
    o.budget_clock = clock == "wall" ? ik::BudgetClock::wall : ik::BudgetClock::thread_cpu;
    try {
      robot_ = std::make_unique<afford::robot::Robot>(afford::robot::Robot::load(robot_file));
    } catch (const afford::robot::ModelError& e) {
      throw afford::ParameterError(e.what());
    }
    solver_ = std::make_unique<ik::WholeBodyIk>(*robot_, o);
    server_ = std::make_unique<afford::ServiceServer<IkRequest, IkReply>>(
        ctx.node(), service, [this](const IkRequest& r) { return answer(r); },
        afford::ServiceOptions{.threads = threads});
    AFFORD_LOG_INFO("serving '{}' for {} ({} joints)", service, robot_->model.name(),
                    robot_->model.dof());
  }

 private:
  IkReply answer(const IkRequest& r) const {
    try {
      ik::Request req = ik::from_msg(r, robot_->model.dof());
      req.time_budget_s = std::min(req.time_budget_s, max_budget_s_);
      const ik::Result res = solver_->solve(req);
      AFFORD_LOG_INFO("{} target(s): {} in {:.0f} ms, {} seed(s), {}", req.targets.size(),
                      ik::to_string(res.status), res.solve_time_s * 1e3, res.seeds_tried,
                      res.solver_status);
      for (const auto& x : res.residuals)
        if (!x.satisfied())
          AFFORD_LOG_INFO("  violated: {} {:.4f} (tolerance {:.4f})", x.name, x.value, x.tolerance);
      IkReply rep;
      rep.status(ik::to_string(res.status));
      rep.joint_names(robot_->model.joint_names());
      rep.q(std::vector<double>(res.q.data(), res.q.data() + res.q.size()));
      for (const auto& x : res.residuals) {
        afford::msg::IkResidual m;
        m.name(x.name);
        m.value(x.value);
        m.tolerance(x.tolerance);
        m.satisfied(x.satisfied());
        rep.residuals().push_back(m);
      }
      rep.stability_index(res.stability_index);
      rep.solve_time_s(res.solve_time_s);
      rep.seeds_tried(static_cast<uint32_t>(res.seeds_tried));
      rep.solver_status(res.solver_status);
      for (const auto& X : res.X_SE) rep.tcp_poses().push_back(afford::msg::to_msg(X));
      rep.scene_clearance_m(res.scene_clearance_m);
      rep.scene_clearance_between(res.scene_clearance_between);
      return rep;
    } catch (const std::invalid_argument& e) {
      throw afford::BadRequest(e.what());
    } catch (const afford::robot::ModelError& e) {
      throw afford::BadRequest(e.what());
    }
  }

  double max_budget_s_ = 30.0;  // a request cannot hold a handler thread longer
  std::unique_ptr<afford::robot::Robot> robot_;
  std::unique_ptr<ik::WholeBodyIk> solver_;
  std::unique_ptr<afford::ServiceServer<IkRequest, IkReply>> server_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-ik",
      "Whole-body IK with Task Space Regions and static stability (Ipopt) as a DDS service",
      [] { return std::make_unique<IkService>(); });
}
