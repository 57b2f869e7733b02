// afford-sim-camera: a simulated RGB-D camera in a scene. Publishes organized point clouds
// (afford/camera/points) at a set rate and an IMU (afford/camera/imu) rigidly mounted on it. The
// camera is fixed in the scene, or (mount: a link of the robot, e.g. head_camera) rides on the
// simulated robot: each frame is rendered from that link's pose in the robot's newest state
// (afford/robot/state) and stamped with that state's time, so the stamp says exactly where the
// camera was (issue 18, point 1).
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include <afford/core/component.hpp>
#include <afford/core/geometry.hpp>
#include <afford/core/log.hpp>
#include <afford/core/random.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/sensors_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/robot/messages.hpp>
#include <afford/robot/robot_tracker.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/raycast.hpp>
#include <afford/sim/scene.hpp>

namespace {

namespace sim = afford::sim;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kDefaultFrameId = "camera_optical";

Eigen::Matrix3d rpy(const std::vector<double>& v) {
  return afford::rpy_to_matrix(v[0] * kDeg, v[1] * kDeg, v[2] * kDeg);
}

class SimCamera final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto scene_file = p.declare<std::string>(
        "scene", "", "scene file (components/sim/scenes/*.yaml)",
        {.custom = [](const std::string& s) {
          return s.empty() ? std::string("give a scene file") : std::string();
        }});
    const Placement where = declare_placement(p);
    const sim::Intrinsics k = declare_intrinsics(p);
    const sim::DepthNoise n = declare_noise(p);
    rate_hz_ = p.declare_runtime<double>(
        "rate_hz", 10.0, "point cloud rate (Hz; a change takes effect after the current frame)",
        {.min = 0.01, .max = 1000}, [this](const double& hz) { rate_hz_ = hz; });
    declare_imu(p);
    seed_ = static_cast<uint64_t>(p.declare<int64_t>("seed", 1, "noise seed", {.min = 0}));
    frames_ = p.declare<int64_t>("frames", 0, "stop after this many clouds (0: run until stopped)",
                                 {.min = 0});
    frame_id_ = p.declare<std::string>("frame_id", kDefaultFrameId,
                                       "frame of the points (with mount: the mount's name)");
    imu_frame_id_ = p.declare<std::string>("imu_frame_id", "camera_imu", "frame of the IMU");
    const auto cloud_topic =
        p.declare<std::string>("cloud_topic", "afford/camera/points", "point cloud topic");
    const auto imu_topic = p.declare<std::string>("imu_topic", "afford/camera/imu", "IMU topic");

    try {
      scene_ = sim::Scene::load(scene_file);
      place(where);
      camera_ = std::make_unique<sim::Camera>(k, n);
    } catch (const sim::SceneError& e) {
      throw afford::ParameterError(e.what());
    } catch (const afford::robot::ModelError& e) {
      throw afford::ParameterError(e.what());
    } catch (const std::invalid_argument& e) {
      throw afford::ParameterError(e.what());
    }
    caster_ = std::make_unique<sim::RayCaster>(scene_);
    cloud_pub_ = ctx.node().publish<afford::msg::PointCloud>(cloud_topic, afford::Qos::sensor(2));
    if (imu_rate_hz_ > 0)
      imu_pub_ = ctx.node().publish<afford::msg::Imu>(imu_topic, afford::Qos::sensor(20));
    if (tracker_)
      state_sub_ = ctx.node().subscribe<afford::msg::RobotState>(
          where.state_topic, [this](const afford::msg::RobotState& m) { on_state(m); },
          afford::Qos::sensor(10));
    announce(where, k);
  }

  void run(afford::ComponentContext& ctx) override {
    std::jthread imu;
    if (imu_rate_hz_ > 0) imu = std::jthread([this, &ctx] { imu_loop(ctx); });
    afford::msg::PointCloud m;
    m.header().frame_id(frame_id_);
    uint64_t seq = 0;
    const auto period = [this] {
      return std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_.load()));
    };
    ctx.every(period, [&] {
      const auto pose = pose_now();
      if (!pose) return;
      const auto render_start = std::chrono::steady_clock::now();
      const auto frame = camera_->render(*caster_, pose->second, seed_ + seq);
      afford::msg::stamp(m.header(), seq, pose->first);
      m.width(static_cast<uint32_t>(frame.width));
      m.height(static_cast<uint32_t>(frame.height));
      m.is_dense(false);
      auto& pts = m.points();
      pts.resize(frame.points_C.size() * 3);
      for (size_t i = 0; i < frame.points_C.size(); ++i) {
        pts[3 * i] = frame.points_C[i].x();
        pts[3 * i + 1] = frame.points_C[i].y();
        pts[3 * i + 2] = frame.points_C[i].z();
      }
      cloud_pub_.publish(m);
      watch_rate(render_start);
      ++seq;
      if (frames_ > 0 && static_cast<int64_t>(seq) >= frames_) ctx.request_stop();
    });
    stop_imu_ = true;
  }

 private:
  // Says, at most once per kRateWindow, when the frames of the last window came slower than
  // rate_hz (a big image or scene on a slow PC): downstream rates and latencies follow from it.
  void watch_rate(std::chrono::steady_clock::time_point render_start) {
    const auto now = std::chrono::steady_clock::now();
    render_s_ += std::chrono::duration<double>(now - render_start).count();
    ++window_frames_;
    if (window_start_ == std::chrono::steady_clock::time_point{}) window_start_ = now;
    const double elapsed = std::chrono::duration<double>(now - window_start_).count();
    if (elapsed < kRateWindow.count()) return;
    const double achieved = (window_frames_ - 1) / elapsed;  // intervals between the frames
    const double rate_hz = rate_hz_.load();
    if (achieved < kRateTolerance * rate_hz)
      AFFORD_LOG_WARN(
          "cannot keep rate_hz {:g}: {:.2f} Hz over the last {:.0f} s (a frame takes {:.0f} ms to "
          "render); lower rate_hz or the image size",
          rate_hz, achieved, elapsed, 1e3 * render_s_ / window_frames_);
    window_start_ = now;
    window_frames_ = 1;
    render_s_ = 0;
  }
  static constexpr std::chrono::seconds kRateWindow{5};
  static constexpr double kRateTolerance = 0.9;  // below 90 % of rate_hz: said
  std::chrono::steady_clock::time_point window_start_{};
  int window_frames_ = 0;
  double render_s_ = 0;

  // Where the camera is: a scene view, a pose in the world, or a link of the robot.
  struct Placement {
    std::string view, mount, state_topic, robot_file;
    std::vector<double> position, look_at;
  };

  Placement declare_placement(afford::Parameters& p) {
    Placement w;
    w.view = p.declare<std::string>(
        "camera", "", "camera view of the scene (or give position and look_at, or mount)");
    w.mount = p.declare<std::string>(
        "mount", "", "link of the robot the camera rides on (e.g. head_camera; empty: fixed)");
    w.robot_file = p.declare<std::string>("robot", afford::robot::bundled_robot_path(),
                                          "robot description YAML (with mount)");
    w.state_topic = p.declare<std::string>("state_topic", "afford/robot/state",
                                           "robot state topic (with mount)");
    state_max_age_ns_ = static_cast<int64_t>(
        1e9 * p.declare<double>("state_max_age_s", 0.5,
                                "skip a frame when the newest robot state is older (s, with mount)",
                                {.min = 0.001}));
    w.position = p.declare<std::vector<double>>("position", {}, "camera position in the world (m)");
    w.look_at = p.declare<std::vector<double>>("look_at", {}, "point the camera looks at (m)");
    return w;
  }

  void declare_imu(afford::Parameters& p) {
    imu_rate_hz_ = p.declare<double>("imu_rate_hz", 100.0, "IMU rate (Hz; 0: no IMU)",
                                     {.min = 0, .max = 10000});
    imu_sigma_ = p.declare<double>("imu_noise_mps2", 0.02, "accelerometer noise per axis (m/s^2)",
                                   {.min = 0});
    R_CI_ = rpy(p.declare<std::vector<double>>(
        "imu_rpy_deg", {0, 0, 0}, "IMU orientation in the camera frame, R_CI (roll pitch yaw, deg)",
        {.sizes = {3}}));
  }

  // The mount's tracker, or the fixed X_WC (after the scene is loaded). Throws ModelError for a
  // mount that is no link of the robot, SceneError for an unknown view.
  void place(const Placement& w) {
    if (!w.mount.empty()) {
      tracker_ = std::make_unique<afford::robot::RobotTracker>(
          std::make_shared<const afford::robot::Robot>(afford::robot::Robot::load(w.robot_file)));
      tracker_->robot().model.link_index(w.mount);  // throws ModelError naming the model
      mount_ = w.mount;
      if (frame_id_ == kDefaultFrameId) frame_id_ = w.mount;  // the cloud's frame is the link's
    } else if (!w.position.empty() || !w.look_at.empty()) {
      if (w.position.size() != 3 || w.look_at.size() != 3)
        throw afford::ParameterError("position and look_at take 3 numbers each");
      X_WC_ = sim::look_at({w.position[0], w.position[1], w.position[2]},
                           {w.look_at[0], w.look_at[1], w.look_at[2]});
    } else if (!w.view.empty()) {
      X_WC_ = scene_.camera(w.view).X_WC;
    } else if (!scene_.cameras.empty()) {
      X_WC_ = scene_.cameras.front().X_WC;
    } else {
      throw afford::ParameterError("the scene has no camera: give camera, or position and look_at");
    }
  }

  void announce(const Placement& w, const sim::Intrinsics& k) const {
    if (tracker_) {
      AFFORD_LOG_INFO("scene '{}' ({} objects), camera on the robot's {} ('{}'), {}x{} at {} Hz",
                      scene_.name, scene_.objects.size(), w.mount, w.state_topic, k.width, k.height,
                      rate_hz_.load());
      return;
    }
    AFFORD_LOG_INFO("scene '{}' ({} objects), camera at ({:.2f}, {:.2f}, {:.2f}), {}x{} at {} Hz",
                    scene_.name, scene_.objects.size(), X_WC_.translation().x(),
                    X_WC_.translation().y(), X_WC_.translation().z(), k.width, k.height,
                    rate_hz_.load());
  }

  static sim::Intrinsics declare_intrinsics(afford::Parameters& p) {
    sim::Intrinsics k;
    k.width = p.declare<int>("width", k.width, "image width (px)", {.min = 1, .max = 8192});
    k.height = p.declare<int>("height", k.height, "image height (px)", {.min = 1, .max = 8192});
    k.fx = p.declare<double>("fx", k.fx, "focal length x (px)", {.min = 1e-3});
    k.fy = p.declare<double>("fy", k.fy, "focal length y (px)", {.min = 1e-3});
    k.cx = p.declare<double>("cx", (k.width - 1) / 2.0, "principal point x (px)");
    k.cy = p.declare<double>("cy", (k.height - 1) / 2.0, "principal point y (px)");
    return k;
  }

  static sim::DepthNoise declare_noise(afford::Parameters& p) {
    sim::DepthNoise n;
    n.enabled = p.declare<bool>("noise.enabled", n.enabled, "depth noise and missing returns");
    n.sigma_per_m = p.declare<double>("noise.sigma_per_m", n.sigma_per_m,
                                      "k in sigma = sigma_min + k z^2 (1/m)", {.min = 0});
    n.sigma_min_m =
        p.declare<double>("noise.sigma_min_m", n.sigma_min_m, "noise floor (m)", {.min = 0});
    n.min_range_m =
        p.declare<double>("noise.min_range_m", n.min_range_m, "nearest return (m)", {.min = 0});
    n.max_range_m =
        p.declare<double>("noise.max_range_m", n.max_range_m, "farthest return (m)", {.min = 0.01});
    n.max_incidence_deg =
        p.declare<double>("noise.max_incidence_deg", n.max_incidence_deg,
                          "steepest incidence with a return (deg)", {.min = 0, .max = 90});
    n.dropout = p.declare<double>("noise.dropout", n.dropout, "probability of a missing return",
                                  {.min = 0, .max = 1});
    return n;
  }

  void on_state(const afford::msg::RobotState& m) {
    std::string why;
    if (!afford::robot::add_state_msg(*tracker_, m, &why) && bad_states_++ % 100 == 0)
      AFFORD_LOG_WARN("robot state refused ({} so far): {}", bad_states_.load(), why);
  }

  // Where the camera is now and the stamp that says so: the fixed pose now, or the mount's pose
  // in the newest robot state and that state's stamp. nullopt (a frame skipped, with a log line)
  // while no recent state came.
  std::optional<std::pair<int64_t, Eigen::Isometry3d>> pose_now(bool log_skip = true) {
    const int64_t now = afford::msg::realtime_ns();
    if (!tracker_) return std::pair{now, X_WC_};
    const int64_t t = tracker_->newest_ns();
    std::string why;
    const auto at =
        t > 0 && now - t <= state_max_age_ns_ ? tracker_->at(t, mount_, &why) : std::nullopt;
    if (at) return std::pair{t, at->X_WF()};
    if (log_skip && skipped_++ % 20 == 0)
      AFFORD_LOG_WARN("frame skipped ({} so far): no robot state in the last {:.3f} s {}", skipped_,
                      state_max_age_ns_ * 1e-9, why);
    return std::nullopt;
  }

  void imu_loop(afford::ComponentContext& ctx) {
    afford::msg::Imu m;
    m.header().frame_id(imu_frame_id_);
    m.orientation_covariance()[0] = -1;  // no orientation estimate
    const double var = imu_sigma_ * imu_sigma_;
    for (int i = 0; i < 3; ++i) m.linear_acceleration_covariance()[4 * i] = var;
    uint64_t seq = 0;
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / imu_rate_hz_));
    auto next = std::chrono::steady_clock::now();
    while (!stop_imu_ && !ctx.stop_requested()) {
      auto rng = afford::SplitMix64::for_item(seed_ ^ 0x1a2b3c, seq);
      next += period;
      const auto pose = pose_now(false);  // the frames' skips are logged
      if (!pose) {
        std::this_thread::sleep_until(next);
        continue;
      }
      // At rest an accelerometer measures the reaction to gravity: -g, in its own frame.
      const Eigen::Vector3d a_I =
          -(R_CI_.transpose() * pose->second.linear().transpose() * scene_.gravity_W);
      afford::msg::stamp(m.header(), seq, pose->first);
      m.linear_acceleration().x(a_I.x() + imu_sigma_ * rng.normal());
      m.linear_acceleration().y(a_I.y() + imu_sigma_ * rng.normal());
      m.linear_acceleration().z(a_I.z() + imu_sigma_ * rng.normal());
      imu_pub_.publish(m);
      ++seq;
      std::this_thread::sleep_until(next);
    }
  }

  sim::Scene scene_;
  std::unique_ptr<sim::RayCaster> caster_;
  std::unique_ptr<sim::Camera> camera_;
  Eigen::Isometry3d X_WC_ = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R_CI_ = Eigen::Matrix3d::Identity();
  std::atomic<double> rate_hz_{10};  // runtime: afford param set
  double imu_rate_hz_ = 100, imu_sigma_ = 0.02;
  uint64_t seed_ = 1;
  int64_t frames_ = 0;
  std::string frame_id_, imu_frame_id_;
  std::atomic<bool> stop_imu_{false};
  std::unique_ptr<afford::robot::RobotTracker> tracker_;  // with mount: the robot's states
  std::string mount_;
  int64_t state_max_age_ns_ = 500'000'000;
  std::atomic<uint64_t> skipped_{0}, bad_states_{0};
  afford::Publisher<afford::msg::PointCloud> cloud_pub_;
  afford::Publisher<afford::msg::Imu> imu_pub_;
  afford::Subscription state_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-sim-camera",
      "Simulated RGB-D camera (Kinect-like depth noise) and IMU in a scene",
      [] { return std::make_unique<SimCamera>(); });
}
