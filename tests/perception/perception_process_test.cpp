// afford-sim-camera and afford-perception as processes over DDS: the camera's clouds and IMU become
// Primitives; bad frames are skipped with a clear log line and the next frame is processed.
#include <condition_variable>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/sensors_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/stance.hpp>

#include "scene_accuracy.hpp"
#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;
using afford::testing::eventually;

const std::string kScenes = AFFORD_SCENES_DIR;

// Collects Primitives messages.
struct Inbox {
  std::mutex m;
  std::condition_variable cv;
  std::vector<afford::msg::Primitives> got;
  bool wait_for(size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, timeout, [&] { return got.size() >= n; });
  }
};

afford::Subscription listen(afford::Node& node, Inbox& inbox, const std::string& topic) {
  return node.subscribe<afford::msg::Primitives>(
      topic,
      [&inbox](const afford::msg::Primitives& p) {
        std::lock_guard lock(inbox.m);
        inbox.got.push_back(p);
        inbox.cv.notify_all();
      },
      afford::Qos::events(50));
}

// The IMU mounted with the given rotation in the camera (R_CI), which both processes are told.
void camera_to_primitives(const std::string& imu_rpy_deg) {
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  Inbox inbox;
  auto sub = listen(node, inbox, "afford/perception/primitives");
  Child perception({bin("afford-perception"), "--set", "imu_rpy_deg=" + imu_rpy_deg});
  Child camera({bin("afford-sim-camera"), "--set", "scene=" + kScenes + "/staircase.yaml", "--set",
                "camera=front_2m", "--set", "rate_hz=4", "--set", "imu_rpy_deg=" + imu_rpy_deg});
  ASSERT_TRUE(inbox.wait_for(2, 30s)) << perception.stderr_text() << camera.stderr_text();
  std::lock_guard lock(inbox.m);
  const auto& p = inbox.got.back();
  EXPECT_EQ(p.header().frame_id(), "camera_optical");
  EXPECT_EQ(p.input_points(), 640u * 480u);
  // Up from the IMU: the camera looks 23.5 deg down (front_2m), so up in the optical frame is
  // (0, -cos 23.5, -sin 23.5).
  EXPECT_NEAR(p.up().y(), -0.917, 0.01);
  EXPECT_NEAR(p.up().z(), -0.398, 0.01);
  int treads = 0, cylinders = 0;
  for (const auto& q : p.primitives()) {
    treads += q.type() == afford::msg::PRIMITIVE_PLANE &&
              q.gravity_relation() == afford::msg::GRAVITY_HORIZONTAL_UP && q.area() > 0.2;
    cylinders += q.type() == afford::msg::PRIMITIVE_CYLINDER;
  }
  EXPECT_GE(treads, 4) << "floor and treads";
  EXPECT_GE(cylinders, 3) << "handrails and posts";
}

TEST(PerceptionProcess, SimulatedCameraToPrimitivesWithImuGravity) {
  camera_to_primitives("[0, 0, 0]");
}

TEST(PerceptionProcess, ImuMountedRotatedInTheCamera) {
  camera_to_primitives("[90, 0, -30]");
}

int cylinders_in(const afford::msg::Primitives& p) {
  int n = 0;
  for (const auto& q : p.primitives()) n += q.type() == afford::msg::PRIMITIVE_CYLINDER;
  return n;
}

// `afford param set` (issue 24): the segmentation parameters change while perception runs; the
// frames after the change are segmented with them (here: no cylinder search).
TEST(PerceptionProcess, SegmentationParametersChangeWhileItRuns) {
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  Inbox inbox;
  auto sub = listen(node, inbox, "afford/perception/primitives");
  Child perception({bin("afford-perception"), "--name", "tuned-perception"});
  Child camera({bin("afford-sim-camera"), "--set", "scene=" + kScenes + "/staircase.yaml", "--set",
                "camera=front_2m", "--set", "rate_hz=4", "--set", "noise.enabled=false"});
  ASSERT_TRUE(inbox.wait_for(1, 60s)) << perception.stderr_text() << camera.stderr_text();
  {
    std::lock_guard lock(inbox.m);
    EXPECT_GE(cylinders_in(inbox.got.back()), 3) << "handrails and posts";
  }
  const auto set = afford::testing::run(
      {bin("afford"), "param", "set", "tuned-perception", "segmentation.cylinders", "false"}, 60s);
  ASSERT_EQ(set.exit_code, 0) << set.err << perception.stderr_text();
  EXPECT_NE(set.out.find("segmentation.cylinders = false (was true)"), std::string::npos)
      << set.out;
  // A frame being segmented at the change, and one already waiting, may still use the old set.
  size_t after = 0;
  {
    std::lock_guard lock(inbox.m);
    after = inbox.got.size() + 2;
  }
  ASSERT_TRUE(inbox.wait_for(after + 2, 60s)) << perception.stderr_text();
  std::lock_guard lock(inbox.m);
  for (size_t i = after; i < inbox.got.size(); ++i)
    EXPECT_EQ(cylinders_in(inbox.got[i]), 0) << "frame " << inbox.got[i].header().seq();
}

afford::msg::PointCloud to_msg(const afford::perception::Cloud& c, uint64_t seq) {
  afford::msg::PointCloud m;
  m.header().frame_id("camera_optical");
  m.header().seq(seq);
  m.width(c.width);
  m.height(c.height);
  for (const auto& p : c.points_S) {
    m.points().push_back(p.x());
    m.points().push_back(p.y());
    m.points().push_back(p.z());
  }
  return m;
}

TEST(PerceptionProcess, BadFramesAreSkippedAndTheNextOneIsProcessed) {
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  Inbox inbox;
  auto sub = listen(node, inbox, "test/primitives");
  auto pub = node.publish<afford::msg::PointCloud>("test/points", afford::Qos::sensor(2));
  Child perception({bin("afford-perception"), "--set", "cloud_topic=test/points", "--set",
                    "primitives_topic=test/primitives", "--set", "gravity=[0, 8.9978, 3.9084]"});
  ASSERT_TRUE(pub.wait_for_subscriptions(1, 20s)) << perception.stderr_text();
  ASSERT_TRUE(sub.wait_for_publications(1, 20s)) << perception.stderr_text();
  const auto scene = afford::sim::Scene::load(kScenes + "/staircase.yaml");
  const auto good = afford::test::render_cloud(scene, "front_2m", 5);

  afford::msg::PointCloud empty;  // width and height 0
  empty.header().seq(1);
  afford::msg::PointCloud mismatch = to_msg(good, 2);
  mismatch.points().resize(1000);
  afford::perception::Cloud nan = good;
  for (auto& q : nan.points_S) q.setConstant(std::numeric_limits<float>::quiet_NaN());
  const std::vector<std::pair<afford::msg::PointCloud, std::string>> bad = {
      {empty, "empty point cloud"},
      {mismatch, "needs 921600 floats"},
      {to_msg(nan, 3), "no valid point"}};
  // Sensor QoS is best effort: under load a sample can be lost, so a frame is sent again (at most
  // 20 times, 0.5 s apart) until its log line shows that it arrived.
  const auto deliver = [&](const afford::msg::PointCloud& m, const std::string& why) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      pub.publish(m);
      if (eventually([&] { return perception.stderr_text().find(why) != std::string::npos; },
                     500ms))
        return true;
    }
    return false;
  };
  for (const auto& [m, why] : bad) {
    ASSERT_TRUE(deliver(m, why)) << "expected a log line with '" << why << "':\n"
                                 << perception.stderr_text();
  }
  EXPECT_TRUE(perception.running());
  pub.publish(to_msg(good, 4));
  ASSERT_TRUE(inbox.wait_for(1, 15s)) << perception.stderr_text();
  std::lock_guard lock(inbox.m);
  ASSERT_EQ(inbox.got.size(), 1u) << "bad frames publish nothing";
  EXPECT_EQ(inbox.got[0].header().seq(), 4u) << "the source frame's header";
  EXPECT_GT(inbox.got[0].primitives().size(), 10u);
  EXPECT_TRUE(perception.running());
}

// The cloud's frame is a link of the robot: each Primitives message carries X_WS and X_SC from the
// robot's state at the cloud's stamp (here two states 20 ms apart around it, the head turned
// between them: the pose is the interpolated one); a cloud with no state near its stamp is skipped
// with a log line and the process goes on.
TEST(PerceptionProcess, PrimitivesCarryTheRobotPoseAtTheCloudsStamp) {
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  Inbox inbox;
  auto sub = listen(node, inbox, "test/primitives");
  auto pub = node.publish<afford::msg::PointCloud>("test/points", afford::Qos::sensor(2));
  auto states =
      node.publish<afford::msg::RobotState>("afford/robot/state", afford::Qos::sensor(10));
  Child perception({bin("afford-perception"), "--set", "cloud_topic=test/points", "--set",
                    "primitives_topic=test/primitives", "--set", "gravity=[0, 8.9978, 3.9084]"});
  ASSERT_TRUE(pub.wait_for_subscriptions(1, 20s)) << perception.stderr_text();
  ASSERT_TRUE(states.wait_for_subscriptions(1, 20s)) << perception.stderr_text();
  ASSERT_TRUE(sub.wait_for_publications(1, 20s)) << perception.stderr_text();
  const auto scene = afford::sim::Scene::load(kScenes + "/staircase.yaml");
  auto cloud = to_msg(afford::test::render_cloud(scene, "front_2m", 5), 1);
  cloud.header().frame_id("head_camera");
  const int64_t t = afford::msg::realtime_ns();
  afford::msg::set_time(cloud.header().stamp(), t);
  // No state yet: skipped, said so (best effort: sent again until the line shows).
  bool said = false;
  for (int attempt = 0; attempt < 20 && !said; ++attempt) {
    pub.publish(cloud);
    said = eventually(
        [&] {
          return perception.stderr_text().find("no robot pose at the cloud's stamp") !=
                 std::string::npos;
        },
        500ms);
  }
  ASSERT_TRUE(said) << perception.stderr_text();

  const auto robot = afford::robot::Robot::load(afford::robot::bundled_robot_path());
  const auto& m = robot.model;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.3, -0.2, 0);
  const auto state = [&](int64_t stamp, double yaw) {
    afford::msg::RobotState s;
    afford::msg::stamp(s.header(), 0, stamp);
    s.X_WS(afford::msg::to_msg(X_WS));
    s.joint_names(m.joint_names());
    Eigen::VectorXd q = robot.description.rest_posture;
    q[m.joint_index("neck_yaw")] = yaw;
    s.positions(std::vector<double>(q.data(), q.data() + q.size()));
    return s;
  };
  cloud.header().seq(2);
  bool got = false;
  for (int attempt = 0; attempt < 20 && !got; ++attempt) {
    states.publish(state(t - 10'000'000, 0.2));
    states.publish(state(t + 10'000'000, 0.4));
    pub.publish(cloud);
    got = inbox.wait_for(1, 500ms);
  }
  ASSERT_TRUE(got) << perception.stderr_text();
  std::lock_guard lock(inbox.m);
  const auto& p = inbox.got[0];
  ASSERT_TRUE(p.has_robot_pose());
  afford::robot::RobotData data(m);
  Eigen::VectorXd q = robot.description.rest_posture;
  q[m.joint_index("neck_yaw")] = 0.3;  // half way between the two states
  afford::robot::forward_kinematics(m, data, q, afford::robot::stance_root(robot));
  const Eigen::Isometry3d X_SC = afford::robot::frame_pose(m, data, m.link_index("head_camera"));
  EXPECT_TRUE(afford::msg::from_msg(p.X_SC()).isApprox(X_SC, 1e-6));
  EXPECT_TRUE(afford::msg::from_msg(p.X_WS()).isApprox(X_WS, 1e-9));
  EXPECT_TRUE(perception.running());
}

TEST(PerceptionProcess, ZeroGravityParameterIsAConfigurationError) {
  Child perception({bin("afford-perception"), "--set", "gravity=[0, 0, 0]"});
  EXPECT_EQ(perception.wait(20s), afford::kExitConfig);
  EXPECT_NE(perception.stderr_text().find("gravity must not be zero"), std::string::npos)
      << perception.stderr_text();
}

// A camera asked for more frames than it can render says so (its rate is what downstream gets).
TEST(PerceptionProcess, SimCameraSaysWhenItCannotKeepItsRate) {
  Child camera({bin("afford-sim-camera"), "--set", "scene=" + kScenes + "/staircase.yaml", "--set",
                "camera=front_2m", "--set", "rate_hz=1000", "--set", "imu_rate_hz=0"});
  EXPECT_TRUE(eventually(
      [&] { return camera.stderr_text().find("cannot keep rate_hz 1000") != std::string::npos; },
      60s))
      << camera.stderr_text();
}

}  // namespace
