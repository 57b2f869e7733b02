// afford-example-talker: publishes a moving pose (a point on a circle) at a set rate.
#include <chrono>
#include <cmath>

#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/examples/trajectory.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/msg/time.hpp>

namespace {

class Talker final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    rate_hz_ =
        p.declare<double>("rate_hz", 10.0, "publication rate (Hz)", {.min = 0.01, .max = 10000});
    radius_m_ = p.declare<double>("radius_m", 0.5, "radius of the circle (m)", {.min = 0});
    height_m_ =
        p.declare<double>("height_m", 1.0, "height of the circle above the world origin (m)");
    omega_ = p.declare<double>("omega_rad_per_s", 0.5, "angular speed on the circle (rad/s)");
    count_ = p.declare<int64_t>("count", 0, "stop after this many samples (0: run until stopped)",
                                {.min = 0});
    frame_ = p.declare<std::string>("frame_id", "world", "frame of the published pose");
    const auto topic =
        p.declare<std::string>("topic", "afford/examples/pose", "topic to publish on");
    pub_ = ctx.node().publish<afford::msg::PoseStamped>(topic, afford::Qos::sensor());
  }

  void run(afford::ComponentContext& ctx) override {
    const auto t0 = std::chrono::steady_clock::now();
    afford::msg::PoseStamped m;
    m.header().frame_id(frame_);
    m.child_frame_id("example_point");
    uint64_t seq = 0;
    ctx.every(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_)), [&] {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto c = afford::examples::circle_pose(t, radius_m_, height_m_, omega_);
      afford::msg::stamp(m.header(), seq++);
      m.pose().position().x(c.p_WP_W[0]);
      m.pose().position().y(c.p_WP_W[1]);
      m.pose().position().z(c.p_WP_W[2]);
      m.pose().orientation().x(c.q_WP[0]);
      m.pose().orientation().y(c.q_WP[1]);
      m.pose().orientation().z(c.q_WP[2]);
      m.pose().orientation().w(c.q_WP[3]);
      pub_.publish(m);
      if (seq == 1) AFFORD_LOG_INFO("publishing on '{}' at {} Hz", pub_.topic(), rate_hz_);
      if (count_ > 0 && static_cast<int64_t>(seq) >= count_) ctx.request_stop();
    });
  }

 private:
  double rate_hz_ = 10, radius_m_ = 0.5, height_m_ = 1, omega_ = 0.5;
  int64_t count_ = 0;
  std::string frame_;
  afford::Publisher<afford::msg::PoseStamped> pub_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(argc, argv, "afford-example-talker",
                               "Publishes a pose moving on a circle (example component)",
                               [] { return std::make_unique<Talker>(); });
}
