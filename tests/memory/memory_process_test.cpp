// Issue 18, points 2 and 3 over DDS: afford-memory in the live pipeline (the simulated robot's
// head camera on the table scene -> perception -> affordances -> memory). The table top keeps one
// id across frames; a late joiner gets the belief; a verification result rejects its support, which
// is then not proposed again and stays rejected through re-perception; queries select by state; a
// frame without the robot's pose is refused with a log line and the memory goes on; `afford memory
// list` prints the belief.
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <afford/core/node.hpp>
#include <afford/core/service.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/memory_traits.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/msg/verification_traits.hpp>
#include <afford/reachability/generator.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;

const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";
constexpr double kTableTopZ = 0.76;  // components/sim/scenes/table.yaml

// The latest of a topic's messages, and how many came.
template <typename M>
struct Latest {
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<M> last;
  size_t count = 0;
  afford::Subscription sub;
  Latest(afford::Node& node, const std::string& topic, afford::Qos qos) {
    sub = node.subscribe<M>(
        topic,
        [this](const M& m) {
          std::lock_guard lock(mutex);
          last = m;
          ++count;
          cv.notify_all();
        },
        qos);
  }
  // Waits (bounded) until pred(last) holds; returns that message.
  template <typename P>
  std::optional<M> wait(P pred, std::chrono::seconds timeout) {
    std::unique_lock lock(mutex);
    if (!cv.wait_for(lock, timeout, [&] { return last && pred(*last); })) return std::nullopt;
    return last;
  }
};

// The table top's support by the right hand in a belief: its hypothesis and primitive.
const afford::msg::MemoryHypothesis* table_support(const afford::msg::Belief& b) {
  for (const auto& h : b.hypotheses()) {
    const auto& x = h.hypothesis();
    if (x.affordance() == "support" && x.end_effector() == "right_hand" &&
        std::abs(x.tsr().X_SW().position().z() - kTableTopZ) < 0.03)
      return &h;
  }
  return nullptr;
}

TEST(MemoryProcess, BeliefAcrossFramesWithVerificationFedBack) {
  const auto robot = afford::robot::Robot::load(kRobot);
  const std::string map = afford::reachability::generate_maps(
      robot, {afford::reachability::coarse_options("right_hand")},
      "/tmp/afford-memory-process-" + std::to_string(::getpid()) + "-")[0];
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  Latest<afford::msg::AffordanceHypotheses> proposals(node, "afford/memory/hypotheses",
                                                      afford::Qos::events(50));
  Child memory({bin("afford-memory")});
  Child sim_robot({bin("afford-sim-robot"), "--set", "stance=[0.55, 0, 0]", "--set",
                   "posture=[neck_yaw=-0.42, neck_pitch=0.68]"});
  Child affordances({bin("afford-affordances"), "--set", "maps=[" + map + "]"});
  Child perception({bin("afford-perception")});
  Child camera({bin("afford-sim-camera"), "--set",
                "scene=" + std::string(AFFORD_SCENES_DIR) + "/table.yaml", "--set", "rate_hz=4",
                "--set", "mount=head_camera"});
  const auto logs = [&] { return memory.stderr_text() + affordances.stderr_text(); };

  // Frames fuse into one table top: after 4 frames its support hypothesis has kept its id.
  std::optional<afford::msg::Belief> b1;
  {
    Latest<afford::msg::Belief> belief(node, "afford/memory/belief", afford::Qos::state());
    b1 = belief.wait(
        [](const afford::msg::Belief& b) {
          const auto* h = table_support(b);
          return h && h->observations() >= 4;
        },
        60s);
    ASSERT_TRUE(b1) << logs();
  }
  const auto* h1 = table_support(*b1);
  const uint32_t id = h1->id();
  EXPECT_EQ(h1->verification(), "unverified");
  EXPECT_EQ(b1->header().frame_id(), "world");
  size_t tops = 0;
  for (const auto& p : b1->primitives())
    tops += std::abs(p.primitive().pose().position().z() - kTableTopZ) < 0.03;
  EXPECT_EQ(tops, 1u) << "the table top is one entry, not one per frame";

  // A late joiner gets the belief at once (transient local).
  Latest<afford::msg::Belief> late(node, "afford/memory/belief", afford::Qos::state());
  ASSERT_TRUE(late.wait([](const auto&) { return true; }, 10s));

  // afford-verify's result: the support gave way.
  auto result_pub = node.publish<afford::msg::VerificationResult>("afford/verification/result",
                                                                  afford::Qos::events());
  ASSERT_TRUE(result_pub.wait_for_subscriptions(1, 10s));
  afford::msg::VerificationResult r;
  afford::msg::stamp(r.header(), 1);
  r.hypothesis_id(id);
  r.affordance("support");
  r.end_effector("right_hand");
  r.decision("rejected");
  r.reason("gives way");
  r.peak_force_n(1.5);
  r.displacement_m(0.05);
  result_pub.publish(r);
  const uint64_t frames_then = b1->frames();
  // Re-perceived (3 frames on), it stays rejected under the same id, and is not proposed.
  const auto b2 = late.wait(
      [&](const afford::msg::Belief& b) {
        return b.results() >= 1 && b.frames() >= frames_then + 3;
      },
      60s);
  ASSERT_TRUE(b2) << logs();
  const auto* h2 = table_support(*b2);
  ASSERT_NE(h2, nullptr);
  EXPECT_EQ(h2->id(), id);
  EXPECT_EQ(h2->verification(), "rejected");
  EXPECT_EQ(h2->last_reason(), "gives way");
  EXPECT_GT(h2->observations(), h1->observations());
  // The proposals of a frame fused after b2 went out (the result applied): a later stamp. Those
  // held now may be of a frame before the result (seen under load).
  const int64_t b2_ns = afford::msg::to_ns(b2->header().stamp());
  const auto p = proposals.wait(
      [&](const auto& m) { return afford::msg::to_ns(m.header().stamp()) > b2_ns; }, 10s);
  ASSERT_TRUE(p);
  for (const auto& x : p->hypotheses()) {
    EXPECT_NE(x.id(), id) << "a rejected hypothesis is proposed again";
    EXPECT_NE(x.verification(), "rejected");
  }
  EXPECT_GT(p->hypotheses().size(), 0u);

  // Queries.
  afford::ServiceClient<afford::msg::MemoryQueryRequest, afford::msg::MemoryQueryReply> query(
      node, "afford/memory/query");
  afford::msg::MemoryQueryRequest q;
  q.verification("rejected");
  const auto a = query.call(q, 10s);
  ASSERT_TRUE(a.ok()) << a.error;
  ASSERT_EQ(a.reply.hypotheses().size(), 1u);
  EXPECT_EQ(a.reply.hypotheses()[0].id(), id);
  q.verification("");
  q.reachable("maybe");
  const auto bad = query.call(q, 10s);
  EXPECT_EQ(bad.status, afford::CallStatus::bad_request);
  EXPECT_NE(bad.error.find("reachable 'maybe'"), std::string::npos) << bad.error;

  // `afford memory list`, as a table and as JSON, on this test's domain.
  Child table({bin("afford"), "memory", "list"});
  ASSERT_EQ(table.wait(30s), 0) << table.stderr_text();
  const std::string text = table.stdout_text();
  std::cout << text;
  EXPECT_NE(text.find("surfaces (world frame)"), std::string::npos) << text;
  EXPECT_NE(text.find("rejected (gives way, 1.5 N, 50.0 mm; 1 tries)"), std::string::npos) << text;
  Child json({bin("afford"), "memory", "list", "--json"});
  ASSERT_EQ(json.wait(30s), 0) << json.stderr_text();
  const auto j = nlohmann::json::parse(json.stdout_text());
  EXPECT_GE(j["hypotheses"].size(), 1u);
  bool rejected_in_json = false;
  for (const auto& h : j["hypotheses"])
    rejected_in_json |= h["id"] == id && h["verification"] == "rejected";
  EXPECT_TRUE(rejected_in_json);

  // A frame without the robot's pose: refused with a log line; the memory goes on.
  auto prim_pub = node.publish<afford::msg::Primitives>("afford/perception/primitives",
                                                        afford::Qos::events(50));
  ASSERT_TRUE(prim_pub.wait_for_subscriptions(2, 10s));
  afford::msg::Primitives bare;
  afford::msg::stamp(bare.header(), 999999);
  bare.header().frame_id("head_camera");
  prim_pub.publish(bare);
  EXPECT_TRUE(afford::testing::eventually(
      [&] { return memory.stderr_text().find("no robot pose") != std::string::npos; }, 30s))
      << memory.stderr_text();
  const uint64_t frames_now = late.wait([](const auto&) { return true; }, 1s)->frames();
  ASSERT_TRUE(late.wait([&](const auto& b) { return b.frames() >= frames_now + 2; }, 30s))
      << "the memory stopped fusing after a bad frame\n"
      << logs();
  EXPECT_TRUE(memory.running());
}

}  // namespace
