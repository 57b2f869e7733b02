// afford-ft-sim: a simulated ATI Net CAN OEM board on a SocketCAN bus. Answers the driver's
// requests from a configurable calibration; the gauges come from a wrench that is constant,
// scripted (a keyframe profile) or taken from a DDS topic (the contact simulation), plus noise.
// Faults for tests: dropped, delayed and corrupted answers, error bits in the status word.
#include <atomic>
#include <mutex>
#include <thread>

#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/core/random.hpp>
#include <afford/hal/can/socket.hpp>
#include <afford/hal/ft/board_sim.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/msg/eigen_conversions.hpp>

namespace {

namespace can = afford::hal::can;
namespace ft = afford::hal::ft;
using Clock = std::chrono::steady_clock;

class FtSim final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    interface_ = p.declare<std::string>("interface", "can0", "SocketCAN interface to answer on");
    const auto board_file = p.declare<std::string>(
        "board", "", "board file: serial, firmware, calibrations (docs/hal.md; empty: built-in)");
    const int base_id =
        p.declare<int>("base_id", -1, "CAN base id (-1: the board file's, else 0x20)",
                       {.min = -1, .max = ft::kMaxBaseId});
    source_ = p.declare<std::string>("source", "constant",
                                     "where the wrench comes from: constant, profile or topic",
                                     {.custom = [](const std::string& s) {
                                       return s == "constant" || s == "profile" || s == "topic"
                                                  ? std::string()
                                                  : std::string("give constant, profile or topic");
                                     }});
    const auto wrench = p.declare<std::vector<double>>(
        "wrench", {0, 0, 0, 0, 0, 0}, "the constant wrench: fx fy fz (N) tx ty tz (N m)",
        {.sizes = {6}});
    const auto profile_file =
        p.declare<std::string>("profile", "", "wrench profile file (source: profile)");
    const auto input_topic = p.declare<std::string>(
        "input_topic", "afford/sim/ft/applied_wrench",
        "WrenchStamped in the sensor frame (source: topic), e.g. from the contact simulation");
    noise_force_ =
        p.declare<double>("noise.force_n", 0.0, "force noise per axis, sigma (N)", {.min = 0});
    noise_torque_ =
        p.declare<double>("noise.torque_nm", 0.0, "torque noise per axis, sigma (N m)", {.min = 0});
    const ft::Faults f = declare_faults(p);
    const int status = p.declare<int>("status", 0, "status bits reported in every gauge answer",
                                      {.min = 0, .max = 0xFFFF});
    try {
      ft::BoardConfig config =
          board_file.empty() ? ft::BoardConfig{} : ft::BoardConfig::load(board_file);
      if (base_id >= 0) config.base_id = static_cast<uint8_t>(base_id);
      config.status = static_cast<uint16_t>(status);
      board_ = std::make_unique<ft::BoardSim>(config);
      faults_ = std::make_unique<ft::FaultInjector>(f);
      ft::Vector6 w;
      for (int i = 0; i < 6; ++i) w[i] = wrench[i];
      if (source_ == "profile") {
        if (profile_file.empty())
          throw afford::ParameterError("source profile needs a profile file");
        profile_ = ft::WrenchProfile::load(profile_file);
      } else {
        profile_ = ft::WrenchProfile::constant(w);
      }
    } catch (const ft::ConfigError& e) {
      throw afford::ParameterError(e.what());
    } catch (const std::invalid_argument& e) {
      throw afford::ParameterError(e.what());
    }
    // Only frames of this board: the simulator need not see the rest of the bus.
    can::SocketOptions so;
    so.filters.push_back({uint32_t{board_->config().base_id} << 4, 0x7F0, false});
    so.error_frames = false;
    socket_.emplace(interface_, so);
    if (source_ == "topic") subscribe_input(ctx.node(), input_topic);
    AFFORD_LOG_INFO("board 0x{:02X} (serial {}, {} calibrations) on {}, wrench from {}",
                    board_->config().base_id, board_->config().serial,
                    board_->config().calibrations.size(), interface_, source_);
  }

  void run(afford::ComponentContext& ctx) override {
    const auto start = Clock::now();
    uint64_t n = 0;
    while (!ctx.stop_requested()) {
      const auto ev = socket_->receive(std::chrono::milliseconds(50));
      if (!ev) continue;
      const auto* frame = std::get_if<can::Frame>(&*ev);
      if (!frame) continue;
      auto answers = board_->answer(*frame, wrench_now(Clock::now() - start, n++));
      if (answers.empty()) continue;
      const auto wait = faults_->apply(answers);
      if (wait.count() > 0) std::this_thread::sleep_for(wait);
      for (const auto& a : answers) {
        const auto st = socket_->send(a);
        if (st != can::SendStatus::ok && ++send_failures_ % 1000 == 1)
          AFFORD_LOG_WARN("send failed ({}): {}", can::to_string(st), socket_->last_error());
      }
    }
    const auto& c = board_->counters();
    AFFORD_LOG_INFO(
        "answered {} requests ({} malformed, {} saturated); faults: {} dropped, {} "
        "corrupted, {} delayed",
        c.requests, c.malformed, c.saturated, faults_->dropped(), faults_->corrupted(),
        faults_->delayed());
  }

 private:
  // Faults of the answers (drop, corrupt, delay) and the noise and fault seed (seed_).
  ft::Faults declare_faults(afford::Parameters& p) {
    ft::Faults f;
    f.drop = p.declare<double>("faults.drop", 0.0, "probability an answer frame is dropped",
                               {.min = 0, .max = 1});
    f.corrupt = p.declare<double>("faults.corrupt", 0.0,
                                  "probability an answer frame gets a wrong DLC or unknown opcode",
                                  {.min = 0, .max = 1});
    f.delay =
        p.declare<double>("faults.delay", 0.0, "probability the answers to a request are delayed",
                          {.min = 0, .max = 1});
    f.delay_by = std::chrono::microseconds(
        p.declare<int>("faults.delay_us", 0, "by how long (us)", {.min = 0, .max = 10'000'000}));
    seed_ =
        static_cast<uint64_t>(p.declare<int64_t>("seed", 1, "noise and fault seed", {.min = 0}));
    f.seed = seed_ ^ 0x5eedfa17ULL;
    return f;
  }

  // The wrench from a topic (e.g. the contact simulation's), non-finite ones refused.
  void subscribe_input(afford::Node& node, const std::string& topic) {
    input_ = node.subscribe<afford::msg::WrenchStamped>(
        topic,
        [this](const afford::msg::WrenchStamped& m) {
          const ft::Vector6 w = afford::msg::from_msg(m.wrench());
          if (!w.allFinite()) {
            AFFORD_LOG_WARN("ignoring a non-finite wrench on the input topic");
            return;
          }
          std::lock_guard lock(mutex_);
          topic_wrench_ = w;
        },
        afford::Qos::sensor(5));
  }

  ft::Vector6 wrench_now(Clock::duration t, uint64_t n) {
    ft::Vector6 w;
    if (source_ == "topic") {
      std::lock_guard lock(mutex_);
      w = topic_wrench_;
    } else {
      w = profile_.at(std::chrono::duration<double>(t).count());
    }
    if (noise_force_ > 0 || noise_torque_ > 0) {
      auto rng = afford::SplitMix64::for_item(seed_, n);
      for (int i = 0; i < 6; ++i) w[i] += (i < 3 ? noise_force_ : noise_torque_) * rng.normal();
    }
    return w;
  }

  std::string interface_, source_;
  double noise_force_ = 0, noise_torque_ = 0;
  uint64_t seed_ = 1, send_failures_ = 0;
  std::unique_ptr<ft::BoardSim> board_;
  std::unique_ptr<ft::FaultInjector> faults_;
  ft::WrenchProfile profile_;
  std::optional<can::Socket> socket_;
  afford::Subscription input_;
  std::mutex mutex_;
  ft::Vector6 topic_wrench_ = ft::Vector6::Zero();
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(argc, argv, "afford-ft-sim",
                               "Simulated ATI Net CAN OEM force-torque board on SocketCAN",
                               [] { return std::make_unique<FtSim>(); });
}
