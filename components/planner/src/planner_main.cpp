// afford-planner: whole-body configurations for goals over the affordance hypotheses (Fig. 10).
// Takes the first AffordanceHypotheses message, prints the reachable hypotheses, chooses for each
// goal its hypotheses (afford/planner/goals.hpp), asks the IK service for a statically stable
// configuration utilising them, prints each result and writes them all to a JSON result file
// (default: $AFFORD_RUN_DIR/<name>-result.json when a scenario launcher runs it).
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/affordances/messages.hpp>
#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/ik/messages.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/ik_traits.hpp>
#include <afford/planner/goals.hpp>

namespace {

namespace pl = afford::planner;
using afford::msg::IkReply;
using afford::msg::IkRequest;

class Planner final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto goals = p.declare<std::vector<std::string>>(
        "goals",
        {"grasp=hold:right_hand", "grasp_and_step=hold:right_hand+support:right_foot:z=0.1..0.3"},
        "NAME=AFFORDANCE:END_EFFECTOR[:z=MIN..MAX][+...] (the defaults: Fig. 10 on the staircase)");
    result_file_ = p.declare<std::string>(
        "result_file", "", "JSON results (default: $AFFORD_RUN_DIR/<name>-result.json)");
    budget_s_ = p.declare<double>("time_budget", 5.0, "IK time budget per goal (s)",
                                  {.min = 0.01, .max = 30});
    exit_when_done_ =
        p.declare<bool>("exit_when_done", true, "end (exit 0) once every goal is answered");
    const auto hyp_topic = p.declare<std::string>(
        "hypotheses_topic", "afford/affordances/hypotheses", "AffordanceHypotheses in");
    const auto ik_service = p.declare<std::string>("ik_service", "afford/ik/solve", "IK service");
    for (const auto& g : goals) {
      try {
        goals_.push_back(pl::parse_goal(g));
      } catch (const std::invalid_argument& e) {
        throw afford::ParameterError(e.what());
      }
    }
    if (result_file_.empty()) {
      const char* run = std::getenv("AFFORD_RUN_DIR");
      result_file_ = fmt::format("{}/{}-result.json", run && *run ? run : ".", ctx.name());
    }
    ik_ = std::make_unique<afford::ServiceClient<IkRequest, IkReply>>(ctx.node(), ik_service);
    sub_ = ctx.node().subscribe<afford::msg::AffordanceHypotheses>(
        hyp_topic,
        [this](const afford::msg::AffordanceHypotheses& m) {
          std::lock_guard lock(mutex_);
          if (!first_) first_ = m;
        },
        afford::Qos::events(50));
  }

  void run(afford::ComponentContext& ctx) override {
    std::optional<afford::msg::AffordanceHypotheses> m;
    while (!m && !ctx.wait_for_stop(std::chrono::milliseconds(50))) {
      std::lock_guard lock(mutex_);
      m = first_;
    }
    if (!m) return;
    std::vector<afford::affordances::Hypothesis> hs;
    for (const auto& x : m->hypotheses()) {
      try {
        hs.push_back(afford::affordances::from_msg(x));
      } catch (const std::invalid_argument& e) {
        AFFORD_LOG_WARN("hypothesis {} ignored: {}", x.id(), e.what());
      }
    }
    nlohmann::json out;
    out["hypotheses"] = nlohmann::json::array();
    fmt::print("{} hypotheses, {} reachable (Eq. 6):\n", hs.size(), m->reachable_count());
    for (const auto& h : hs) {
      const Eigen::Vector3d c = h.tsr.X_SW.translation();
      if (h.reachable)
        fmt::print(
            "  h{:<3} {:<8} {:<11} at ({:.2f}, {:.2f}, {:.2f}) m in the stance frame, stability "
            "{:.2f}\n",
            h.id, h.affordance, h.end_effector, c.x(), c.y(), c.z(), h.best_stability);
      out["hypotheses"].push_back({{"id", h.id},
                                   {"affordance", h.affordance},
                                   {"end_effector", h.end_effector},
                                   {"reachable", h.reachable},
                                   {"best_stability", h.best_stability},
                                   {"centre_S_m", {c.x(), c.y(), c.z()}}});
    }
    out["goals"] = nlohmann::json::array();
    bool all_solved = true;
    for (const auto& g : goals_) {
      nlohmann::json jg{{"name", g.name}};
      std::string why;
      const auto chosen = pl::choose(g, hs, &why);
      if (!chosen) {
        fmt::print("goal {}: {}\n", g.name, why);
        jg["status"] = "no hypotheses";
        jg["why"] = why;
        all_solved = false;
        out["goals"].push_back(jg);
        continue;
      }
      afford::ik::Request req;
      std::vector<int> ids;
      for (const auto* h : *chosen) {
        req.targets.push_back(afford::ik::target_of(*h));
        ids.push_back(h->id);
      }
      req.time_budget_s = budget_s_;
      const auto r =
          ik_->call(afford::ik::to_msg(req),
                    std::chrono::milliseconds(static_cast<int>(budget_s_ * 1000) + 30000));
      jg["hypotheses"] = ids;
      if (r.status != afford::CallStatus::ok) {
        fmt::print("goal {}: the IK service: {}\n", g.name, r.error);
        jg["status"] = "no answer";
        jg["why"] = r.error;
        all_solved = false;
        out["goals"].push_back(jg);
        continue;
      }
      const auto& rep = r.reply;
      fmt::print("goal {} (hypotheses {}): {} in {:.2f} s, {} seed(s), stability index {:.2f}\n",
                 g.name, fmt::join(ids, ", "), rep.status(), rep.solve_time_s(), rep.seeds_tried(),
                 rep.stability_index());
      for (const auto& x : rep.residuals())
        if (!x.satisfied())
          fmt::print("    violated: {} {:.4f} (tolerance {:.4f})\n", x.name(), x.value(),
                     x.tolerance());
      jg["status"] = rep.status();
      jg["solve_time_s"] = rep.solve_time_s();
      jg["stability_index"] = rep.stability_index();
      jg["joint_names"] = rep.joint_names();
      jg["q"] = rep.q();
      all_solved &= rep.status() == "solved";
      out["goals"].push_back(jg);
    }
    std::ofstream f(result_file_);
    f << out.dump(2) << "\n";
    if (!f) {
      ctx.report_error("cannot write " + result_file_);
      AFFORD_LOG_ERROR("cannot write the result file {}", result_file_);
    } else {
      fmt::print("results written to {}\n", result_file_);
    }
    std::fflush(stdout);
    if (!all_solved) ctx.report_error("not every goal was solved");
    if (!exit_when_done_) ctx.wait_for_stop();
  }

 private:
  std::vector<pl::Goal> goals_;
  std::string result_file_;
  double budget_s_ = 5.0;
  bool exit_when_done_ = true;
  std::unique_ptr<afford::ServiceClient<IkRequest, IkReply>> ik_;
  afford::Subscription sub_;
  std::mutex mutex_;
  std::optional<afford::msg::AffordanceHypotheses> first_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-planner",
      "Whole-body configurations for goals over affordance hypotheses (Fig. 10)",
      [] { return std::make_unique<Planner>(); });
}
