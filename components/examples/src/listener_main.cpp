// afford-example-listener: subscribes to the talker's pose and serves statistics about it.
#include <chrono>
#include <mutex>
#include <thread>

#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/core/rate_meter.hpp>
#include <afford/core/service.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/msg/examples_traits.hpp>

namespace {

using afford::examples::StatsReply;
using afford::examples::StatsRequest;

class Listener final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto topic =
        p.declare<std::string>("topic", "afford/examples/pose", "topic to subscribe to");
    const auto service =
        p.declare<std::string>("service", "afford/examples/stats", "name of the stats service");
    const int threads = p.declare<int>("service_threads", 2, "threads answering the service",
                                       {.min = 1, .max = 64});
    sub_ = ctx.node().subscribe<afford::msg::PoseStamped>(
        topic, [this](const afford::msg::PoseStamped& m) {
          std::lock_guard lock(mutex_);
          ++received_;
          last_seq_ = m.header().seq();
          rate_.add(std::chrono::steady_clock::now().time_since_epoch().count());
          if (received_ == 1) AFFORD_LOG_INFO("first pose received (seq {})", last_seq_);
        });
    server_ = std::make_unique<afford::ServiceServer<StatsRequest, StatsReply>>(
        ctx.node(), service, [this](const StatsRequest& req) { return stats(req); },
        afford::ServiceOptions{.threads = threads});
  }

  void shutdown(afford::ComponentContext&) override {
    std::lock_guard lock(mutex_);
    AFFORD_LOG_INFO("received {} poses", received_);
  }

 private:
  StatsReply stats(const StatsRequest& req) {
    if (req.delay_ms() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(req.delay_ms()));
    if (req.fail()) throw std::runtime_error("failure requested by the client");
    StatsReply r;
    r.note(req.note());
    std::lock_guard lock(mutex_);
    r.received(received_);
    r.last_seq(last_seq_);
    r.rate_hz(rate_.stats().rate_hz);
    return r;
  }

  std::mutex mutex_;
  uint64_t received_ = 0, last_seq_ = 0;
  afford::RateMeter rate_{50};
  afford::Subscription sub_;
  std::unique_ptr<afford::ServiceServer<StatsRequest, StatsReply>> server_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-example-listener",
      "Counts the talker's poses and serves statistics (example component)",
      [] { return std::make_unique<Listener>(); });
}
