// afford-perception: segments every point cloud of a topic into planes and cylinders and publishes
// a Primitives message per frame. Gravity comes from an IMU topic or a parameter. With the robot's
// state topic, a cloud whose frame is a link of the robot (a head camera) also says where the
// robot and the sensor were at the cloud's stamp (the state interpolated at the stamp); such a
// cloud with no state near its stamp is skipped with a log line.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <numbers>
#include <optional>

#include <afford/core/component.hpp>
#include <afford/core/geometry.hpp>
#include <afford/core/log.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/sensors_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/perception/messages.hpp>
#include <afford/perception/params.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/robot/messages.hpp>
#include <afford/robot/robot_tracker.hpp>

namespace {

namespace per = afford::perception;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kImuSmoothing =
    0.1;  // exponential average of the accelerometer (time constant ~10 samples)

class Perception final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    params_ = per::declare_segmentation_params(p, [this](const per::SegmentationParams& next) {
      std::lock_guard lock(mutex_);
      next_params_ = next;  // the next frame is segmented with them (afford param set)
    });
    const auto gravity = p.declare<std::vector<double>>(
        "gravity", {},
        "gravity in the cloud's frame (m/s^2, any length); empty: from the IMU topic",
        {.sizes = {0, 3}});
    const auto imu_rpy = p.declare<std::vector<double>>(
        "imu_rpy_deg", {0, 0, 0},
        "IMU orientation in the cloud's frame, R_CI (roll pitch yaw, deg)", {.sizes = {0, 3}});
    imu_max_age_s_ =
        p.declare<double>("imu_max_age_s", 1.0,
                          "refuse frames when the last IMU sample is older (s)", {.min = 0.001});
    const auto cloud_topic =
        p.declare<std::string>("cloud_topic", "afford/camera/points", "point cloud topic");
    const auto imu_topic = p.declare<std::string>("imu_topic", "afford/camera/imu",
                                                  "IMU topic (when gravity is empty)");
    const auto out_topic =
        p.declare<std::string>("primitives_topic", "afford/perception/primitives", "output topic");
    const auto state_topic = p.declare<std::string>(
        "state_topic", "afford/robot/state",
        "robot state topic: the sensor's pose at each cloud's stamp (empty: none, offline)");
    const auto robot_file = p.declare<std::string>("robot", afford::robot::bundled_robot_path(),
                                                   "robot description YAML (with state_topic)");
    if (!gravity.empty()) {
      const Eigen::Vector3d g(gravity[0], gravity[1], gravity[2]);
      if (!g.allFinite() || g.norm() < 1e-6)
        throw afford::ParameterError("gravity must not be zero");
      fixed_up_ = -g.normalized();
    }
    R_CI_ = afford::rpy_to_matrix(imu_rpy[0] * kDeg, imu_rpy[1] * kDeg, imu_rpy[2] * kDeg);
    segmenter_ = std::make_unique<per::Segmenter>(params_);
    pub_ = ctx.node().publish<afford::msg::Primitives>(out_topic, afford::Qos::events(50));
    cloud_sub_ = ctx.node().subscribe<afford::msg::PointCloud>(
        cloud_topic,
        [this](const afford::msg::PointCloud& m) {
          std::lock_guard lock(mutex_);
          if (pending_)
            ++dropped_;  // the previous frame was never processed: we are slower than the camera
          pending_ = m;
          cv_.notify_one();
        },
        afford::Qos::sensor(2));
    if (!fixed_up_) {
      imu_sub_ = ctx.node().subscribe<afford::msg::Imu>(
          imu_topic,
          [this](const afford::msg::Imu& m) {
            const Eigen::Vector3d a(m.linear_acceleration().x(), m.linear_acceleration().y(),
                                    m.linear_acceleration().z());
            std::lock_guard lock(mutex_);
            if (!a.allFinite() || a.norm() < 1e-6) {
              ++bad_imu_;
              return;
            }
            // At rest an accelerometer measures -g: it points up.
            imu_up_I_ =
                imu_up_I_.norm() > 0
                    ? ((1 - kImuSmoothing) * imu_up_I_ + kImuSmoothing * a.normalized()).eval()
                    : a.normalized();
            imu_time_ = std::chrono::steady_clock::now();
          },
          afford::Qos::sensor(20));
    }
    if (!state_topic.empty()) subscribe_states(ctx, state_topic, robot_file);
    AFFORD_LOG_INFO("segmenting '{}' -> '{}', gravity from {}, the sensor's pose from {}",
                    cloud_topic, out_topic,
                    fixed_up_ ? "the gravity parameter" : "'" + imu_topic + "'",
                    state_topic.empty() ? "nowhere (no state_topic)" : "'" + state_topic + "'");
  }

  void run(afford::ComponentContext& ctx) override {
    while (!ctx.stop_requested()) {
      afford::msg::PointCloud frame;
      Eigen::Vector3d up = Eigen::Vector3d::Zero();
      {
        std::unique_lock lock(mutex_);
        cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return pending_.has_value(); });
        if (!pending_) continue;
        frame = std::move(*pending_);
        pending_.reset();
        if (next_params_) {
          params_ = *next_params_;
          next_params_.reset();
          segmenter_ = std::make_unique<per::Segmenter>(params_);
        }
        if (fixed_up_) {
          up = *fixed_up_;
        } else if (imu_up_I_.norm() > 0 &&
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - imu_time_)
                           .count() <= imu_max_age_s_) {
          up = R_CI_ * imu_up_I_;
        }
      }
      process(ctx, frame, up);
    }
  }

 private:
  void subscribe_states(afford::ComponentContext& ctx, const std::string& topic,
                        const std::string& robot_file) {
    try {
      tracker_ = std::make_unique<afford::robot::RobotTracker>(
          std::make_shared<const afford::robot::Robot>(afford::robot::Robot::load(robot_file)));
    } catch (const afford::robot::ModelError& e) {
      throw afford::ParameterError(e.what());
    }
    state_sub_ = ctx.node().subscribe<afford::msg::RobotState>(
        topic,
        [this](const afford::msg::RobotState& m) {
          std::string why;
          if (!afford::robot::add_state_msg(*tracker_, m, &why) && bad_states_++ % 100 == 0)
            AFFORD_LOG_WARN("robot state refused ({} so far): {}", bad_states_.load(), why);
        },
        afford::Qos::sensor(10));
  }

  // The robot's pose at the cloud's stamp: none without a state topic or for a cloud whose frame is
  // no link of the robot (a camera fixed in the room); InputError when the states do not cover the
  // stamp of a sensor on the robot.
  std::optional<per::RobotPose> robot_pose(const afford::msg::Header& h) const {
    if (!tracker_ || !tracker_->has_frame(h.frame_id())) return std::nullopt;
    std::string why;
    const auto at = tracker_->at(afford::msg::to_ns(h.stamp()), h.frame_id(), &why);
    if (!at)
      throw per::InputError(fmt::format("no robot pose at the cloud's stamp: {}",
                                        why.empty() ? "no robot state yet" : why));
    return per::RobotPose{at->X_WS, at->X_SF};
  }

  void process(afford::ComponentContext& ctx, const afford::msg::PointCloud& frame,
               const Eigen::Vector3d& up) {
    try {
      if (up.norm() == 0) {
        throw per::InputError(
            fmt::format("no IMU sample in the last {} s: gravity unknown", imu_max_age_s_));
      }
      const per::Cloud cloud = per::from_msg(frame);
      const auto pose = robot_pose(frame.header());
      const auto result = segmenter_->segment(cloud, up);
      pub_.publish(per::to_msg(result, frame.header(), up, pose));
      ++frames_;
      if (frames_ == 1 || frames_ % 100 == 0) {
        AFFORD_LOG_INFO("frame {}: {} primitives in {:.1f} ms ({} frames dropped while busy)",
                        frame.header().seq(), result.primitives.size(), result.timing.total,
                        dropped_);
      }
    } catch (const per::InputError& e) {
      ++errors_;
      AFFORD_LOG_WARN("frame {} ({}) skipped: {}", frame.header().seq(), frame.header().frame_id(),
                      e.what());
      ctx.report_error(e.what());
    }
  }

  per::SegmentationParams params_;
  std::optional<per::SegmentationParams> next_params_;  // changed at run time; guarded by mutex_
  std::unique_ptr<per::Segmenter> segmenter_;
  std::optional<Eigen::Vector3d> fixed_up_;
  Eigen::Matrix3d R_CI_ = Eigen::Matrix3d::Identity();
  double imu_max_age_s_ = 1.0;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<afford::msg::PointCloud> pending_;
  Eigen::Vector3d imu_up_I_ = Eigen::Vector3d::Zero();
  std::chrono::steady_clock::time_point imu_time_;
  uint64_t dropped_ = 0, bad_imu_ = 0, frames_ = 0, errors_ = 0;
  std::atomic<uint64_t> bad_states_{0};
  std::unique_ptr<afford::robot::RobotTracker> tracker_;  // with state_topic
  afford::Publisher<afford::msg::Primitives> pub_;
  afford::Subscription cloud_sub_, imu_sub_, state_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-perception",
      "Segments point clouds into planes and cylinders (environmental primitives)",
      [] { return std::make_unique<Perception>(); });
}
