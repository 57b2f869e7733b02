// afford-ik: the whole-body IK as a DDS service ("afford/ik/solve"): targets (TSRs, e.g. of
// affordance hypotheses) in, a statically stable configuration with its residuals out.
#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/ik/ik.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/ik_traits.hpp>

namespace {

using afford::msg::IkReply;
using afford::msg::IkRequest;
namespace ik = afford::ik;

class IkService final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto robot_file =
        p.declare<std::string>("robot", AFFORD_DEFAULT_ROBOT, "robot description YAML");
    const auto service = p.declare<std::string>("service", "afford/ik/solve", "service name");
    const int threads =
        p.declare<int>("threads", 1, "requests solved at once", {.min = 1, .max = 16});
    ik::Options o;
    o.stance_width_m = p.declare<double>(
        "stance_width_m", 0.0, "distance of the soles (m; 0: as at rest, as the maps)", {.min = 0});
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
    ik::Request req;
    const int dof = robot_->model.dof();
    try {
      for (const auto& t : r.targets()) {
        ik::Target x;
        x.end_effector = t.end_effector();
        x.name = t.name().empty() ? t.end_effector() : t.name();
        x.tsr.X_SW = afford::msg::from_msg(t.tsr().X_SW());
        x.tsr.T_we = afford::msg::from_msg(t.tsr().T_we());
        for (int i = 0; i < 6; ++i) {
          x.tsr.bounds(i, 0) = t.tsr().bounds()[2 * i];
          x.tsr.bounds(i, 1) = t.tsr().bounds()[2 * i + 1];
          if (!(x.tsr.bounds(i, 0) <= x.tsr.bounds(i, 1)))
            throw std::invalid_argument("TSR bounds: min > max or NaN");
        }
        for (const auto& h : t.pose_hints()) x.pose_hints.push_back(afford::msg::from_msg(h));
        req.targets.push_back(x);
      }
      if (r.stability_margin_m() > 0) req.stability_margin_m = r.stability_margin_m();
      if (r.time_budget_s() > 0) req.time_budget_s = std::min(r.time_budget_s(), kMaxBudgetS);
      for (const auto& s : r.seeds()) {
        if (static_cast<int>(s.size()) != dof)
          throw std::invalid_argument(
              fmt::format("a seed has {} values, the robot {} joints", s.size(), dof));
        req.extra_seeds.push_back(Eigen::Map<const Eigen::VectorXd>(s.data(), dof));
      }
      const ik::Result res = solver_->solve(req);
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
      return rep;
    } catch (const std::invalid_argument& e) {
      throw afford::BadRequest(e.what());
    } catch (const afford::robot::ModelError& e) {
      throw afford::BadRequest(e.what());
    }
  }

  static constexpr double kMaxBudgetS = 30.0;  // a request cannot hold a handler thread longer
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
