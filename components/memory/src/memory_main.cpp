// afford-memory: the affordance memory (issue 18) as a process. Fuses every frame (its Primitives
// from afford-perception, with the robot's pose at the cloud's stamp, and the AffordanceHypotheses
// afford-affordances made from them: they share the header) into the belief, attaches every
// VerificationResult of afford-verify, and publishes
// - the belief (afford/memory/belief, state QoS: a late joiner gets the last one),
// - the hypotheses to act on (afford/memory/hypotheses, an AffordanceHypotheses in the latest
//   frame's stance with the memory's stable ids and verification states, rejected ones left out:
//   what afford-planner and afford-verify read instead of one frame's), and just before it the
//   scene they name (afford/memory/primitives: every surface kept, in that frame, the same header),
// and answers queries (afford/memory/query).
#include <chrono>
#include <deque>
#include <fstream>
#include <mutex>

#include <nlohmann/json.hpp>

#include <afford/affordances/messages.hpp>
#include <afford/core/component.hpp>
#include <afford/core/files.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/core/stats.hpp>
#include <afford/memory/messages.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/memory_traits.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/msg/verification_traits.hpp>

namespace {

namespace mem = afford::memory;

// Frames kept while their other half is awaited: hypotheses come ~0.1 s after their primitives and
// clouds at 30 Hz at most (16 frames: half a second of them).
constexpr size_t kFramesKept = 16;

struct Topics {
  std::string primitives, hypotheses, results, belief, proposals, surfaces, query;
};

class Memory final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const Topics t = declare_topics(p);
    try {
      memory_ = std::make_unique<mem::AffordanceMemory>(declare_options(p));
    } catch (const std::invalid_argument& e) {
      throw afford::ParameterError(e.what());
    }
    with_hypotheses_ = !t.hypotheses.empty();
    summary_file_ = p.declare<std::string>(
        "summary_file", "", "JSON at exit: frames, latency from a cloud to its belief (ms)");
    auto& node = ctx.node();
    belief_pub_ = node.publish<afford::msg::Belief>(t.belief, afford::Qos::state());
    proposals_pub_ =
        node.publish<afford::msg::AffordanceHypotheses>(t.proposals, afford::Qos::events(50));
    surfaces_pub_ = node.publish<afford::msg::Primitives>(t.surfaces, afford::Qos::events(50));
    prim_sub_ = node.subscribe<afford::msg::Primitives>(
        t.primitives, [this, &ctx](const afford::msg::Primitives& m) { on_primitives(ctx, m); },
        afford::Qos::events(50));
    if (with_hypotheses_)
      hyp_sub_ = node.subscribe<afford::msg::AffordanceHypotheses>(
          t.hypotheses,
          [this, &ctx](const afford::msg::AffordanceHypotheses& m) { on_hypotheses(ctx, m); },
          afford::Qos::events(50));
    result_sub_ = node.subscribe<afford::msg::VerificationResult>(
        t.results, [this](const afford::msg::VerificationResult& m) { on_result(m); },
        afford::Qos::events());
    query_ = std::make_unique<
        afford::ServiceServer<afford::msg::MemoryQueryRequest, afford::msg::MemoryQueryReply>>(
        node, t.query, [this](const afford::msg::MemoryQueryRequest& r) { return answer(r); });
    std::lock_guard lock(mutex_);
    publish_belief();  // an empty belief at once: readers know the memory is there
    AFFORD_LOG_INFO("'{}'{} -> '{}', '{}'; results from '{}'", t.primitives,
                    with_hypotheses_ ? " + '" + t.hypotheses + "'" : std::string(), t.belief,
                    t.proposals, t.results);
  }

 private:
  static Topics declare_topics(afford::Parameters& p) {
    Topics t;
    t.primitives = p.declare<std::string>("primitives_topic", "afford/perception/primitives",
                                          "Primitives in (with the robot's pose)");
    t.hypotheses = p.declare<std::string>("hypotheses_topic", "afford/affordances/hypotheses",
                                          "AffordanceHypotheses in (empty: fuse primitives only)");
    t.results = p.declare<std::string>("results_topic", "afford/verification/result",
                                       "VerificationResult in");
    t.belief = p.declare<std::string>("belief_topic", "afford/memory/belief", "Belief out");
    t.proposals = p.declare<std::string>("proposals_topic", "afford/memory/hypotheses",
                                         "AffordanceHypotheses out (stable ids, no rejected)");
    t.surfaces = p.declare<std::string>(
        "surfaces_topic", "afford/memory/primitives",
        "Primitives out: the surfaces kept, in the proposals' frame, ids the memory's");
    t.query = p.declare<std::string>("query_service", "afford/memory/query", "query service");
    return t;
  }

  static mem::MemoryOptions declare_options(afford::Parameters& p) {
    mem::MemoryOptions o;
    o.normal_tolerance_deg = p.declare<double>("normal_tolerance_deg", o.normal_tolerance_deg,
                                               "association: normals or axes agree within (deg)",
                                               {.min = 0.1, .max = 90});
    o.plane_distance_m =
        p.declare<double>("plane_distance_m", o.plane_distance_m,
                          "association: a plane this near the stored one (m)", {.min = 1e-4});
    o.overlap_gap_m = p.declare<double>("overlap_gap_m", o.overlap_gap_m,
                                        "association: outlines this near overlap (m)", {.min = 0});
    o.axis_distance_m =
        p.declare<double>("axis_distance_m", o.axis_distance_m,
                          "association: cylinder axes this near (m)", {.min = 1e-4});
    o.radius_tolerance_m = p.declare<double>("radius_tolerance_m", o.radius_tolerance_m,
                                             "association: radii within (m)", {.min = 1e-4});
    o.fusion_window = p.declare<int>("fusion_window", o.fusion_window,
                                     "parameters averaged over at most this many views",
                                     {.min = 1, .max = 100000});
    o.forget_after_misses =
        p.declare<int>("forget_after_misses", o.forget_after_misses,
                       "frames in view and not seen before an entry is forgotten", {.min = 1});
    auto& v = o.view;
    v.width = p.declare<int>("image_width", v.width, "camera image width (px)", {.min = 1});
    v.height = p.declare<int>("image_height", v.height, "camera image height (px)", {.min = 1});
    v.fx = p.declare<double>("fx", v.fx, "camera focal length x (px)", {.min = 1e-3});
    v.fy = p.declare<double>("fy", v.fy, "camera focal length y (px)", {.min = 1e-3});
    v.cx = p.declare<double>("cx", v.cx, "principal point x (px)");
    v.cy = p.declare<double>("cy", v.cy, "principal point y (px)");
    v.max_range_m = p.declare<double>("max_range_m", v.max_range_m,
                                      "farther than this is not in view (m)", {.min = 0.1});
    return o;
  }

  void on_primitives(afford::ComponentContext& ctx, const afford::msg::Primitives& m) {
    std::lock_guard lock(mutex_);
    if (!with_hypotheses_) return fuse(ctx, m, nullptr);
    const auto h = std::find_if(pending_hyps_.begin(), pending_hyps_.end(), [&](const auto& x) {
      return afford::msg::same_frame(x.header(), m.header());
    });
    if (h != pending_hyps_.end()) {  // its hypotheses came first
      const auto hyps = *h;
      pending_hyps_.erase(h);
      return fuse(ctx, m, &hyps);
    }
    keep(pending_prims_, m);
  }

  void on_hypotheses(afford::ComponentContext& ctx, const afford::msg::AffordanceHypotheses& m) {
    std::lock_guard lock(mutex_);
    const auto p = std::find_if(pending_prims_.begin(), pending_prims_.end(), [&](const auto& x) {
      return afford::msg::same_frame(x.header(), m.header());
    });
    if (p == pending_prims_.end()) return keep(pending_hyps_, m);
    const auto prims = *p;
    pending_prims_.erase(p);
    fuse(ctx, prims, &m);
  }

  template <typename M>
  static void keep(std::deque<M>& q, const M& m) {
    q.push_back(m);
    if (q.size() > kFramesKept) q.pop_front();
  }

  void fuse(afford::ComponentContext& ctx, const afford::msg::Primitives& prims,
            const afford::msg::AffordanceHypotheses* hyps) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const auto frame = mem::frame_from_msgs(prims, hyps);
      const auto r = memory_->update(frame);
      update_ms_ =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      last_stamp_ns_ = afford::msg::to_ns(prims.header().stamp());
      if (r.added || r.forgotten || memory_->updates() % 100 == 1)
        AFFORD_LOG_INFO("frame {}: {} fused, {} new, {} forgotten: {} surfaces, {} hypotheses",
                        prims.header().seq(), r.fused, r.added, r.forgotten,
                        memory_->primitives().size(), memory_->hypotheses().size());
      publish_belief();
      publish_proposals(prims, frame);
      note_latency(last_stamp_ns_);
    } catch (const std::invalid_argument& e) {
      AFFORD_LOG_WARN("frame {} not fused: {}", prims.header().seq(), e.what());
      ctx.report_error(e.what());
    }
  }

  // From the cloud's stamp (the camera's render or capture time) to its belief being out.
  void note_latency(int64_t cloud_ns) {
    if (latencies_ms_.size() >= kMaxLatencies) return;
    latencies_ms_.push_back((afford::msg::realtime_ns() - cloud_ns) * 1e-6);
    update_ms_all_.push_back(update_ms_);
    if (latencies_ms_.size() % kLatencyLogEvery != 0) return;
    auto v = latencies_ms_;
    const double med = afford::quantile(v, 0.5), p95 = afford::quantile(v, 0.95);
    AFFORD_LOG_INFO("cloud -> belief over {} frames: median {:.1f} ms, p95 {:.1f} ms", v.size(),
                    med, p95);
  }

  void shutdown(afford::ComponentContext&) override {
    if (summary_file_.empty()) return;
    std::lock_guard lock(mutex_);
    auto lat = latencies_ms_, upd = update_ms_all_;
    const nlohmann::json j = {{"frames", memory_->updates()},
                              {"results", results_},
                              {"surfaces", memory_->primitives().size()},
                              {"hypotheses", memory_->hypotheses().size()},
                              {"latency_median_ms", afford::quantile(lat, 0.5)},
                              {"latency_p95_ms", afford::quantile(lat, 0.95)},
                              {"update_median_ms", afford::quantile(upd, 0.5)},
                              {"update_p95_ms", afford::quantile(upd, 0.95)}};
    try {
      afford::files::write_atomically(summary_file_, j.dump(2) + "\n");
    } catch (const afford::files::FileError& e) {
      AFFORD_LOG_ERROR("the summary file: {}", e.what());
    }
  }

  void on_result(const afford::msg::VerificationResult& m) {
    std::lock_guard lock(mutex_);
    try {
      const auto rec = mem::record_from_msg(m);
      if (!memory_->apply(rec)) {
        AFFORD_LOG_WARN("verification result for hypothesis {}, which the memory does not hold",
                        m.hypothesis_id());
        return;
      }
      ++results_;
      AFFORD_LOG_INFO("hypothesis {} ({} {}): {} ({}), now {}", m.hypothesis_id(), m.affordance(),
                      m.end_effector(), m.decision(), m.reason(),
                      mem::to_string(memory_->hypothesis(m.hypothesis_id())->state));
      publish_belief();
    } catch (const std::invalid_argument& e) {
      AFFORD_LOG_WARN("verification result ignored: {}", e.what());
    }
  }

  void publish_belief() {
    belief_pub_.publish(mem::belief_msg(*memory_, last_stamp_ns_, results_, update_ms_));
  }

  // The surfaces first: a reader of the proposals finds their scene (the same header) in place.
  void publish_proposals(const afford::msg::Primitives& prims, const mem::Frame& frame) {
    surfaces_pub_.publish(mem::surfaces_msg(*memory_, prims, frame));
    proposals_pub_.publish(afford::affordances::to_msg(memory_->proposals(frame.X_WS),
                                                       prims.header(), frame.X_SC, update_ms_));
  }

  afford::msg::MemoryQueryReply answer(const afford::msg::MemoryQueryRequest& r) {
    mem::Query q;
    try {
      q = mem::query_from_msg(r);
    } catch (const std::invalid_argument& e) {
      throw afford::BadRequest(e.what());
    }
    std::lock_guard lock(mutex_);
    afford::msg::MemoryQueryReply out;
    for (const auto* e : memory_->query(q)) out.hypotheses().push_back(mem::to_msg(*e));
    return out;
  }

  std::mutex mutex_;  // the memory and what is pending: DDS callbacks and queries come on threads
  std::unique_ptr<mem::AffordanceMemory> memory_;
  bool with_hypotheses_ = true;
  std::deque<afford::msg::Primitives> pending_prims_;
  std::deque<afford::msg::AffordanceHypotheses> pending_hyps_;
  int64_t last_stamp_ns_ = 0;
  uint64_t results_ = 0;
  double update_ms_ = 0.0;
  static constexpr size_t kMaxLatencies = 1'000'000;  // ~9 h at 30 Hz
  static constexpr size_t kLatencyLogEvery = 50;      // frames
  std::vector<double> latencies_ms_, update_ms_all_;
  std::string summary_file_;
  afford::Publisher<afford::msg::Belief> belief_pub_;
  afford::Publisher<afford::msg::AffordanceHypotheses> proposals_pub_;
  afford::Publisher<afford::msg::Primitives> surfaces_pub_;
  afford::Subscription prim_sub_, hyp_sub_, result_sub_;
  std::unique_ptr<
      afford::ServiceServer<afford::msg::MemoryQueryRequest, afford::msg::MemoryQueryReply>>
      query_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-memory",
      "The affordance memory: primitives and hypotheses across views, with verification results",
      [] { return std::make_unique<Memory>(); });
}
