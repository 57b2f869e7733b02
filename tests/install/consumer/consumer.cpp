// A user's program against an installed afford: the bundled robot's forward kinematics from the
// installed data folder, and a typed sample over DDS from one participant to another.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>

#include <afford/core/node.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>

using namespace std::chrono_literals;
namespace robot = afford::robot;

int main() {
  const auto r =
      robot::Robot::load(AFFORD_DATA "/components/robot/models/armar4_like/armar4_like.yaml");
  robot::RobotData data(r.model);
  const auto& foot = r.description.end_effector("left_foot");
  const auto& hand = r.description.end_effector("right_hand");
  robot::forward_kinematics(r.model, data, r.description.rest_posture,
                            robot::Root{foot.link, foot.X_LE.inverse()});
  const Eigen::Vector3d p_WH =
      (robot::frame_pose(r.model, data, hand.link) * hand.X_LE).translation();
  std::printf("fk: %d dof, right hand at (%.3f, %.3f, %.3f) m\n", r.model.dof(), p_WH.x(), p_WH.y(),
              p_WH.z());

  afford::Node a(afford::Node::Options{"consumer-a", std::nullopt, std::nullopt});
  afford::Node b(afford::Node::Options{"consumer-b", std::nullopt, std::nullopt});
  std::mutex m;
  std::condition_variable cv;
  double got_x = -1;
  auto sub = b.subscribe<afford::msg::PoseStamped>(
      "consumer/pose",
      [&](const afford::msg::PoseStamped& p) {
        std::lock_guard lock(m);
        got_x = p.pose().position().x();
        cv.notify_all();
      },
      afford::Qos::reliable_stream());
  auto pub = a.publish<afford::msg::PoseStamped>("consumer/pose", afford::Qos::reliable_stream());
  if (!pub.wait_for_subscriptions(1, 10s)) {
    std::fprintf(stderr, "consumer: no subscriber matched in 10 s\n");
    return 1;
  }
  afford::msg::PoseStamped sample;
  sample.pose().position().x(p_WH.x());
  pub.publish(sample);
  std::unique_lock lock(m);
  if (!cv.wait_for(lock, 10s, [&] { return got_x >= 0; })) {
    std::fprintf(stderr, "consumer: the sample did not arrive in 10 s\n");
    return 1;
  }
  std::printf("dds: received pose x = %.3f m\n", got_x);
  return got_x == p_WH.x() ? 0 : 1;
}
