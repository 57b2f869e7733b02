// afford-reachability as a separate process: its answers equal the library's on the same map.
#include <gtest/gtest.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/service.hpp>
#include <afford/msg/reachability_traits.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/reachability/map_store.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::msg::ReachabilityQueryReply;
using afford::msg::ReachabilityQueryRequest;
namespace reach = afford::reachability;

const std::string kModels = AFFORD_ROBOT_MODELS_DIR;

std::string make_map() {
  const auto robot = afford::robot::Robot::load(kModels + "/armar4_like/armar4_like.yaml");
  reach::GenerationOptions o;
  o.grid.min_m = {-0.4, -1.0, 0.4};
  o.grid.max_m = {0.8, 0.4, 1.6};
  o.grid.cell_m = 0.1;
  o.grid.dir_per_face = 3;
  o.grid.twist_bins = 6;
  o.samples = 400000;  // about 1 s on 2 threads; enough to reach a table top
  o.threads = 2;
  const reach::Generator gen(robot, o);
  auto map = gen.make_map();
  gen.run(map);
  const std::string f = "/tmp/afford-reach-service-" + std::to_string(::getpid()) + ".afrm";
  map.save(f);
  return f;
}

TEST(ReachabilityService, AnswersLikeTheLibraryAndRefusesBadRequests) {
  const std::string file = make_map();
  afford::testing::Child service({afford::testing::bin("afford-reachability"), "--set",
                                  "maps=[" + file + "]", "--set",
                                  "robot_urdf=" + kModels + "/armar4_like/armar4_like.urdf"});
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  afford::ServiceClient<ReachabilityQueryRequest, ReachabilityQueryReply> client(
      node, "afford/reachability/query");
  ASSERT_TRUE(client.wait_for_server(20s)) << service.stderr_text();

  // A table top 0.9 m high in front of the robot, palm on it (Table 1: z_eef along the normal n =
  // +z).
  reach::BatchQuery q;
  q.end_effector = "right_hand";
  for (double x = 0.1; x <= 0.5; x += 0.05) {
    for (double y = -0.6; y <= 0.0; y += 0.05) q.points_S.emplace_back(x, y, 0.9);
  }
  q.alignment = reach::AxisAlignment{2, Eigen::Vector3d(0, 0, 1)};
  q.best_k = 6;
  ReachabilityQueryRequest req;
  req.end_effector("right_hand");
  for (const auto& p : q.points_S) {
    afford::msg::Vector3 v;
    v.x(p.x());
    v.y(p.y());
    v.z(p.z());
    req.points().push_back(v);
  }
  req.axis(afford::msg::EEF_AXIS_Z);
  req.direction().z(1);
  req.best_k(6);
  const auto r = client.call(req, 10s);
  ASSERT_TRUE(r.ok()) << r.error;
  const reach::MapStore store({file});
  const auto expect = store.query(q);
  EXPECT_EQ(r.reply.qualities(), expect.qualities);
  ASSERT_EQ(r.reply.best_poses().size(), expect.best.size());
  EXPECT_GT(expect.best.size(), 0u);  // the table top is reachable
  for (std::size_t i = 0; i < expect.best.size(); ++i) {
    EXPECT_EQ(r.reply.best_qualities()[i], expect.best[i].quality);
    EXPECT_EQ(r.reply.best_points()[i], static_cast<uint32_t>(expect.best[i].point));
    EXPECT_NEAR(r.reply.best_poses()[i].position().z(), 0.9, 1e-12);
  }
  EXPECT_EQ(r.reply.kind(), "stability");

  req.end_effector("tail");
  auto bad = client.call(req, 10s);
  EXPECT_EQ(bad.status, afford::CallStatus::bad_request);
  EXPECT_NE(bad.error.find("no map of end effector 'tail'"), std::string::npos) << bad.error;
  req.end_effector("right_hand");
  req.direction().z(0);
  bad = client.call(req, 10s);
  EXPECT_EQ(bad.status, afford::CallStatus::bad_request);
  EXPECT_EQ(service.stop(), afford::kExitOk);
  std::remove(file.c_str());
}

TEST(ReachabilityService, BadMapFileIsAConfigurationError) {
  const std::string bad = afford::testing::write_temp_file("not a map", ".afrm");
  const auto r = afford::testing::run(
      {afford::testing::bin("afford-reachability"), "--set", "maps=[" + bad + "]"}, 20s);
  EXPECT_EQ(r.exit_code, afford::kExitFailure);
  EXPECT_NE(r.err.find("not an afford reachability map"), std::string::npos) << r.err;
  const auto none = afford::testing::run({afford::testing::bin("afford-reachability")}, 20s);
  EXPECT_EQ(none.exit_code, afford::kExitConfig);
  EXPECT_NE(none.err.find("give at least one map"), std::string::npos) << none.err;
  std::remove(bad.c_str());
}

}  // namespace
