// afford-planner: whole-body configurations for goals over the affordance hypotheses (Fig. 10).
// Takes the first AffordanceHypotheses message, prints the reachable hypotheses, chooses for each
// goal its hypotheses (afford/planner/goals.hpp), asks the IK service for a statically stable
// configuration utilising them, prints each result and writes them all to a JSON result file
// (default: $AFFORD_RUN_DIR/<name>-result.json when a scenario launcher runs it). The frame's
// primitives (matched by the hypotheses' header) go to the IK as the scene's obstacles; each
// result names its targets' TCPs (a cylinder's: the distance to its axis) and the smallest
// clearance to the scene.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/affordances/messages.hpp>
#include <afford/core/component.hpp>
#include <afford/core/files.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/ik/messages.hpp>
#include <afford/ik/scene_frames.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/ik_traits.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/planner/goals.hpp>

namespace {

namespace pl = afford::planner;
using afford::msg::IkReply;
using afford::msg::IkRequest;

// A cylinder's region (free about its axis, along it): the TCP's distance to the axis.
std::optional<double> axis_distance(const afford::affordances::Hypothesis& h,
                                    const Eigen::Isometry3d& X_SE) {
  const auto& b = h.tsr.bounds;
  if (!h.outline_W.empty() || b(0, 0) != 0 || b(0, 1) != 0 || b(2, 0) == b(2, 1))
    return std::nullopt;
  return (h.tsr.X_SW.inverse() * X_SE.translation()).head<2>().norm();
}

// Beyond the IK's own time: the service's transport and the solver's set-up (s of slack).
constexpr int kReplyMarginMs = 30000;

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
    max_seeds_ =
        p.declare<int>("max_seeds", afford::ik::Request{}.max_seeds,
                       "IK starts per goal at most (within time_budget)", {.min = 1, .max = 200});
    budget_s_ = p.declare<double>("time_budget", 5.0, "IK time budget per goal (s)",
                                  {.min = 0.01, .max = 30});
    exit_when_done_ =
        p.declare<bool>("exit_when_done", true, "end (exit 0) once every goal is answered");
    scene_ = p.declare<bool>("scene_collisions", true,
                             "send the frame's primitives to the IK as obstacles");
    const auto hyp_topic = p.declare<std::string>(
        "hypotheses_topic", "afford/affordances/hypotheses", "AffordanceHypotheses in");
    const auto prim_topic = p.declare<std::string>(
        "primitives_topic", "afford/perception/primitives", "Primitives in (the scene)");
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
    scene_wait_s_ = p.declare<double>(
        "scene_wait_s", 10.0,
        "wait this long for hypotheses whose frame's primitives arrived too (s), then plan the "
        "first ones without the scene",
        {.min = 0, .max = 600});
    sub_ = ctx.node().subscribe<afford::msg::AffordanceHypotheses>(
        hyp_topic,
        [this](const afford::msg::AffordanceHypotheses& m) {
          std::lock_guard lock(mutex_);
          if (!first_) first_ = m;
          latest_ = m;
        },
        afford::Qos::events(50));
    prim_sub_ = ctx.node().subscribe<afford::msg::Primitives>(
        prim_topic,
        [this](const afford::msg::Primitives& m) {
          std::lock_guard lock(mutex_);
          scenes_.add(m);
        },
        afford::Qos::events(50));
  }

  void run(afford::ComponentContext& ctx) override {
    const auto m = hypotheses_to_plan(ctx);
    if (!m) return;
    const auto hs = hypotheses_of(*m);
    nlohmann::json out;
    out["hypotheses"] = describe(hs, m->reachable_count());
    const auto obstacles = scene_of(*m);
    out["obstacles"] = obstacles.size();
    out["goals"] = nlohmann::json::array();
    bool all_solved = true;
    for (const auto& g : goals_) {
      nlohmann::json jg = plan(g, hs, obstacles);
      all_solved &= jg["status"] == "solved";
      out["goals"].push_back(std::move(jg));
    }
    try {
      afford::files::write_atomically(result_file_, out.dump(2) + "\n");
      fmt::print("results written to {}\n", result_file_);
    } catch (const afford::files::FileError& e) {
      ctx.report_error(e.what());
      AFFORD_LOG_ERROR("the result file: {}", e.what());
    }
    std::fflush(stdout);
    if (!all_solved) ctx.report_error("not every goal was solved");
    if (!exit_when_done_) ctx.wait_for_stop();
  }

 private:
  // The first hypotheses whose frame's primitives arrived too (the planner may subscribe after
  // a frame's primitives went out); after scene_wait_s, the first ones received.
  std::optional<afford::msg::AffordanceHypotheses> hypotheses_to_plan(
      afford::ComponentContext& ctx) {
    std::optional<std::chrono::steady_clock::time_point> since;
    while (!ctx.wait_for_stop(std::chrono::milliseconds(50))) {
      std::lock_guard lock(mutex_);
      if (!first_) continue;
      if (!since) since = std::chrono::steady_clock::now();
      if (!scene_) return first_;
      if (latest_ && scenes_.has(latest_->header())) return latest_;
      if (std::chrono::steady_clock::now() - *since > std::chrono::duration<double>(scene_wait_s_))
        return first_;
    }
    return std::nullopt;
  }

  static std::vector<afford::affordances::Hypothesis> hypotheses_of(
      const afford::msg::AffordanceHypotheses& m) {
    std::vector<afford::affordances::Hypothesis> hs;
    for (const auto& x : m.hypotheses()) {
      try {
        hs.push_back(afford::affordances::from_msg(x));
      } catch (const std::invalid_argument& e) {
        AFFORD_LOG_WARN("hypothesis {} ignored: {}", x.id(), e.what());
      }
    }
    return hs;
  }

  static nlohmann::json describe(const std::vector<afford::affordances::Hypothesis>& hs,
                                 uint32_t reachable) {
    auto out = nlohmann::json::array();
    fmt::print("{} hypotheses, {} reachable (Eq. 6):\n", hs.size(), reachable);
    for (const auto& h : hs) {
      const Eigen::Vector3d c = h.tsr.X_SW.translation();
      if (h.reachable)
        fmt::print(
            "  h{:<3} {:<8} {:<11} at ({:.2f}, {:.2f}, {:.2f}) m in the stance frame, stability "
            "{:.2f}{}\n",
            h.id, h.affordance, h.end_effector, c.x(), c.y(), c.z(), h.best_stability,
            h.verification.empty() ? "" : ", " + h.verification);
      out.push_back({{"id", h.id},
                     {"affordance", h.affordance},
                     {"end_effector", h.end_effector},
                     {"reachable", h.reachable},
                     {"best_stability", h.best_stability},
                     {"centre_S_m", {c.x(), c.y(), c.z()}},
                     {"verification", h.verification}});
    }
    return out;
  }

  // The obstacles of the hypotheses' frame (issue 17): its primitives, seen from X_SC.
  std::vector<afford::ik::Obstacle> scene_of(const afford::msg::AffordanceHypotheses& m) {
    if (!scene_) return {};
    std::lock_guard lock(mutex_);
    try {
      if (const auto obstacles = scenes_.obstacles_of(m)) {
        fmt::print("scene: {} obstacles from the frame's primitives\n", obstacles->size());
        return *obstacles;
      }
    } catch (const std::exception& e) {
      AFFORD_LOG_WARN("the frame's primitives are malformed ({}): planning without the scene",
                      e.what());
      return {};
    }
    AFFORD_LOG_WARN(
        "no Primitives message of the hypotheses' frame (seq {}) arrived: planning "
        "without scene collisions",
        m.header().seq());
    return {};
  }

  nlohmann::json plan(const pl::Goal& g, const std::vector<afford::affordances::Hypothesis>& hs,
                      const std::vector<afford::ik::Obstacle>& obstacles) {
    nlohmann::json jg{{"name", g.name}};
    std::string why;
    const auto chosen = pl::choose(g, hs, &why);
    if (!chosen) {
      fmt::print("goal {}: {}\n", g.name, why);
      jg["status"] = "no hypotheses";
      jg["why"] = why;
      return jg;
    }
    afford::ik::Request req;
    std::vector<int> ids;
    for (const auto* h : *chosen) {
      req.targets.push_back(afford::ik::target_of(*h));
      ids.push_back(h->id);
    }
    req.time_budget_s = budget_s_;
    req.max_seeds = max_seeds_;
    req.obstacles = obstacles;
    // The IK's budget counts its CPU time: on a loaded PC it answers by its wall ceiling.
    const auto r = ik_->call(
        afford::ik::to_msg(req),
        std::chrono::milliseconds(static_cast<int>(afford::ik::effective_budget_s(budget_s_) *
                                                   afford::ik::kCpuBudgetWallCeiling * 1000) +
                                  kReplyMarginMs));
    jg["hypotheses"] = ids;
    if (r.status != afford::CallStatus::ok) {
      fmt::print("goal {}: the IK service: {}\n", g.name, r.error);
      jg["status"] = "no answer";
      jg["why"] = r.error;
      return jg;
    }
    report(g, ids, *chosen, r.reply, jg);
    return jg;
  }

  static void report(const pl::Goal& g, const std::vector<int>& ids,
                     const std::vector<const afford::affordances::Hypothesis*>& chosen,
                     const IkReply& rep, nlohmann::json& jg) {
    fmt::print("goal {} (hypotheses {}): {} in {:.2f} s, {} seed(s), stability index {:.2f}\n",
               g.name, fmt::join(ids, ", "), rep.status(), rep.solve_time_s(), rep.seeds_tried(),
               rep.stability_index());
    jg["violated"] = nlohmann::json::array();
    for (const auto& x : rep.residuals())
      if (!x.satisfied()) {
        fmt::print("    violated: {} {:.4f} (tolerance {:.4f})\n", x.name(), x.value(),
                   x.tolerance());
        jg["violated"].push_back(
            {{"name", x.name()}, {"value", x.value()}, {"tolerance", x.tolerance()}});
      }
    jg["targets"] = nlohmann::json::array();
    for (std::size_t k = 0; k < chosen.size() && k < rep.tcp_poses().size(); ++k) {
      const Eigen::Isometry3d X_SE = afford::msg::from_msg(rep.tcp_poses()[k]);
      const Eigen::Vector3d p = X_SE.translation();
      nlohmann::json jt{{"hypothesis", chosen[k]->id}, {"tcp_S_m", {p.x(), p.y(), p.z()}}};
      std::string axis;
      if (const auto d = axis_distance(*chosen[k], X_SE)) {
        jt["tcp_to_axis_m"] = *d;
        axis = fmt::format(", {:.4f} m from the axis", *d);
      }
      fmt::print("    h{} {} {}: TCP at ({:.3f}, {:.3f}, {:.3f}) m{}\n", chosen[k]->id,
                 chosen[k]->affordance, chosen[k]->end_effector, p.x(), p.y(), p.z(), axis);
      jg["targets"].push_back(std::move(jt));
    }
    if (std::isfinite(rep.scene_clearance_m())) {
      fmt::print("    smallest clearance to the scene: {:.3f} m ({})\n", rep.scene_clearance_m(),
                 rep.scene_clearance_between());
      jg["scene_clearance_m"] = rep.scene_clearance_m();
      jg["scene_clearance_between"] = rep.scene_clearance_between();
    }
    jg["status"] = rep.status();
    jg["solve_time_s"] = rep.solve_time_s();
    jg["seeds_tried"] = rep.seeds_tried();
    jg["stability_index"] = rep.stability_index();
    jg["joint_names"] = rep.joint_names();
    jg["q"] = rep.q();
  }

  std::vector<pl::Goal> goals_;
  std::string result_file_;
  double budget_s_ = 5.0;
  int max_seeds_ = 12;
  bool exit_when_done_ = true;
  bool scene_ = true;
  std::unique_ptr<afford::ServiceClient<IkRequest, IkReply>> ik_;
  afford::Subscription sub_, prim_sub_;
  std::mutex mutex_;
  std::optional<afford::msg::AffordanceHypotheses> first_, latest_;
  double scene_wait_s_ = 10.0;
  afford::ik::SceneFrames scenes_;  // the last frames' primitives
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-planner",
      "Whole-body configurations for goals over affordance hypotheses (Fig. 10)",
      [] { return std::make_unique<Planner>(); });
}
