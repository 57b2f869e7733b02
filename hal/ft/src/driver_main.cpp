// afford-ft-driver: the ATI Net CAN OEM force-torque sensor on SocketCAN. Reads the board's
// calibration at start, polls the strain gauges at a set rate, publishes the wrench (N, N m,
// sensor QoS) on afford/ft/wrench and the sensor's health on afford/ft/status; software tare via
// the service afford/ft/tare. Survives a silent board, a bus that goes down and comes back, and
// garbage on the bus: everything is counted and reported, nothing stops the loop.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <afford/core/component.hpp>
#include <afford/core/files.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/core/stats.hpp>
#include <afford/hal/can/socket.hpp>
#include <afford/hal/ft/driver.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/ft_traits.hpp>
#include <afford/msg/time.hpp>

namespace {

namespace can = afford::hal::can;
namespace ft = afford::hal::ft;
using Clock = std::chrono::steady_clock;

using afford::msg::realtime_ns;
using afford::msg::wrench_to_msg;

afford::msg::CanBusState to_msg(can::BusState s) {
  switch (s) {
    case can::BusState::unknown:
      return afford::msg::CAN_BUS_UNKNOWN;
    case can::BusState::active:
      return afford::msg::CAN_BUS_ACTIVE;
    case can::BusState::warning:
      return afford::msg::CAN_BUS_WARNING;
    case can::BusState::passive:
      return afford::msg::CAN_BUS_PASSIVE;
    case can::BusState::bus_off:
      return afford::msg::CAN_BUS_OFF;
    case can::BusState::down:
      return afford::msg::CAN_BUS_DOWN;
  }
  return afford::msg::CAN_BUS_UNKNOWN;
}

// Median and 99th percentile of latencies (us); the vector is reordered.
std::pair<double, double> median_p99(std::vector<double>& v) {
  const double med = afford::quantile(v, 0.5);
  return {med, afford::quantile(v, 0.99)};
}

class FtDriverComponent final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    interface_ = p.declare<std::string>("interface", "can0", "SocketCAN interface of the sensor");
    ft::DriverOptions o;
    o.base_id = static_cast<uint8_t>(p.declare<int>("base_id", ft::kDefaultBaseId,
                                                    "the board's CAN base id (7 bits)",
                                                    {.min = 0, .max = ft::kMaxBaseId}));
    o.calibration_index = static_cast<uint8_t>(p.declare<int>(
        "calibration_index", 0, "board calibration to activate", {.min = 0, .max = 15}));
    rate_hz_ =
        p.declare<double>("rate_hz", 1000.0, "gauge poll rate (Hz)", {.min = 1, .max = 20000});
    const double answer_timeout_ms = p.declare<double>(
        "answer_timeout_ms", 20.0,
        "a request unanswered this long is missing (ms; polls are pipelined)", {.min = 0.01});
    stale_after_ms_ = p.declare<double>("stale_after_ms", 5.0,
                                        "a wrench older than this is stale (ms)", {.min = 0.1});
    o.stale_after = std::chrono::microseconds(static_cast<int64_t>(stale_after_ms_ * 1000));
    o.query_timeout = std::chrono::milliseconds(p.declare<int>(
        "query_timeout_ms", 20, "start-up queries: wait for each answer (ms)", {.min = 1}));
    reinit_after_ms_ = p.declare<double>(
        "reinit_after_ms", 20.0,
        "stale this long: read the calibration again before polling (the board may have rebooted)",
        {.min = 0});
    low_pass_hz_ = p.declare<double>("low_pass_hz", 0.0, "first-order low-pass cutoff (Hz; 0: off)",
                                     {.min = 0});
    tare_samples_ = p.declare<int>("tare_samples", 100, "samples a tare averages", {.min = 1});
    tare_at_start_ = p.declare<bool>("tare_at_start", false, "tare once the first samples come");
    kernel_filter_ = p.declare<bool>(
        "kernel_filter", false,
        "let the kernel drop other nodes' frames (less load; foreign frames are then not counted)");
    frame_id_ = p.declare<std::string>("frame_id", "ft_sensor", "frame of the wrench");
    const auto wrench_topic =
        p.declare<std::string>("wrench_topic", "afford/ft/wrench", "wrench topic");
    const auto status_topic =
        p.declare<std::string>("status_topic", "afford/ft/status", "status topic");
    const auto tare_service =
        p.declare<std::string>("tare_service", "afford/ft/tare", "tare service");
    status_rate_hz_ =
        p.declare<double>("status_rate_hz", 10.0, "status rate (Hz)", {.min = 0.1, .max = 1000});
    rt_priority_ = p.declare<int>("realtime_priority", 0,
                                  "SCHED_FIFO priority of the poll loop (0: normal scheduling)",
                                  {.min = 0, .max = 99});
    reconnect_ms_ =
        p.declare<int>("reconnect_ms", 100, "retry period of a lost interface (ms)", {.min = 1});
    duration_s_ = p.declare<double>("duration_s", 0.0,
                                    "stop after this long (s; 0: run until stopped)", {.min = 0});
    summary_file_ = p.declare<std::string>(
        "summary_file", "", "write the run's counters and latencies here at exit (JSON)");
    period_ = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_));
    o.answer_timeout = std::chrono::microseconds(static_cast<int64_t>(answer_timeout_ms * 1000));
    options_ = o;
    try {
      open_socket();
    } catch (const can::CanError& e) {
      // No SocketCAN, or no such interface, at start: the robot PC lacks it; a restart cannot
      // fix that (exit 69, not restarted by the launcher).
      throw afford::UnavailableError(e.what());
    }
    driver_ = std::make_unique<ft::FtDriver>(*socket_, o);
    driver_->set_low_pass(low_pass_hz_, rate_hz_);
    wrench_pub_ =
        ctx.node().publish<afford::msg::WrenchStamped>(wrench_topic, afford::Qos::sensor(20));
    status_pub_ =
        ctx.node().publish<afford::msg::FtSensorStatus>(status_topic, afford::Qos::state());
    tare_ = std::make_unique<
        afford::ServiceServer<afford::msg::FtTareRequest, afford::msg::FtTareReply>>(
        ctx.node(), tare_service, [this](const afford::msg::FtTareRequest& r) { return tare(r); });
    AFFORD_LOG_INFO("sensor 0x{:02X} on {} at {} Hz (answers within {} ms, stale after {} ms)",
                    o.base_id, interface_, rate_hz_, answer_timeout_ms, stale_after_ms_);
  }

  void run(afford::ComponentContext& ctx) override {
    set_rt_priority();
    const auto start = Clock::now();
    Schedule sch;
    sch.next_poll = sch.next_status = sch.next_init = sch.next_reconnect = start;
    sch.status_period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / status_rate_hz_));
    afford::msg::WrenchStamped m;
    m.header().frame_id(frame_id_);
    const auto on_sample = [&](const ft::Sample& s) { publish_sample(s, m); };
    while (!ctx.stop_requested()) {
      const auto now = Clock::now();
      if (duration_s_ > 0 && now - start >= std::chrono::duration<double>(duration_s_)) break;
      const bool polling = socket_ && driver_->initialized() &&
                           now - last_good_ <= std::chrono::duration<double, std::milli>(
                                                   reinit_after_ms_ + stale_after_ms_);
      connect_or_initialize(now, polling, sch);
      schedule_poll(now, polling, sch);
      // Until the next poll: answers are handled (and wrenches published) the moment they arrive.
      if (socket_)
        driver_->service(std::min(sch.next_poll, sch.next_status), on_sample);
      else
        std::this_thread::sleep_until(std::min(sch.next_poll, sch.next_status));
      check_bus_events();
      report_changes(sch);
    }
    polling_end_ = Clock::now();
    // Requests still in flight are answered (or time out) before the counts are final.
    const auto drain_until = Clock::now() + std::chrono::milliseconds(kDrainMs);
    while (socket_ && driver_->outstanding() > 0 && Clock::now() < drain_until)
      driver_->service(std::min(drain_until, Clock::now() + period_), on_sample);
    publish_status(Clock::now());
    write_summary(Clock::now() - start);
  }

 private:
  // The loop's clock: the next poll, status, initialisation and reconnection, and what was last
  // reported.
  struct Schedule {
    Clock::time_point next_poll, next_status, next_init, next_reconnect;
    Clock::duration status_period{};
    bool was_stale = true, was_polling = false;
    can::BusState last_bus = can::BusState::unknown;
  };

  void set_rt_priority() const {
    if (rt_priority_ <= 0) return;
    sched_param sp{};
    sp.sched_priority = rt_priority_;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      AFFORD_LOG_WARN("cannot use SCHED_FIFO priority {} (needs CAP_SYS_NICE): normal scheduling",
                      rt_priority_);
  }

  void publish_sample(const ft::Sample& s, afford::msg::WrenchStamped& m) {
    last_good_ = Clock::now();
    afford::msg::stamp(m.header(), driver_->counters().samples,
                       s.stamp_ns ? s.stamp_ns : realtime_ns());
    m.wrench(wrench_to_msg(s.wrench_si));
    wrench_pub_.publish(m);
    if (s.stamp_ns) {
      const double lat_us = (realtime_ns() - s.stamp_ns) / 1e3;
      window_latency_us_.push_back(lat_us);
      if (all_latency_us_.size() < kMaxLatencies) all_latency_us_.push_back(lat_us);
    }
    finish_tare_if_done();
  }

  // No socket: reconnect now and then; a socket but no healthy board: initialise it now and then.
  void connect_or_initialize(Clock::time_point now, bool polling, Schedule& sch) {
    if (!socket_) {
      if (now >= sch.next_reconnect) {
        sch.next_reconnect = now + std::chrono::milliseconds(reconnect_ms_);
        reconnect();
      }
    } else if (!polling && now >= sch.next_init) {
      sch.next_init = now + std::chrono::milliseconds(reconnect_ms_);
      initialize();
    }
  }

  void schedule_poll(Clock::time_point now, bool polling, Schedule& sch) {
    if (polling && !sch.was_polling) {
      // Polling (re)starts after a board reading that blocked the loop: the schedule is anchored
      // afresh, the periods that reading took are unpolled (not overrun: nothing was late).
      if (first_poll_ != Clock::time_point{} && sch.next_poll <= now)
        unpolled_ += static_cast<uint64_t>((now - sch.next_poll) / period_);
      sch.next_poll = now;
    }
    sch.was_polling = polling;
    if (polling && now >= sch.next_poll) {
      if (first_poll_ == Clock::time_point{}) first_poll_ = now;
      handle_tare_request();
      if (!driver_->request()) note_send_failure();
      // Absolute schedule: a late cycle does not shift the ones after it; missed ones are skipped.
      sch.next_poll += period_;
      if (sch.next_poll <= now) {
        const auto behind = (now - sch.next_poll) / period_ + 1;
        overruns_ += static_cast<uint64_t>(behind);
        sch.next_poll += behind * period_;
      }
    } else if (!polling && sch.next_poll <= now) {
      // Periods without polling (the board read again after it fell silent) are counted too, so
      // that every period from the first poll on is polled, overrun or unpolled.
      if (first_poll_ != Clock::time_point{})
        unpolled_ += static_cast<uint64_t>((now - sch.next_poll) / period_ + 1);
      sch.next_poll = now + period_;
    }
  }

  // Staleness and bus state changes are logged; the status goes out on a change and periodically.
  void report_changes(Schedule& sch) {
    const auto after = Clock::now();
    const bool stale = driver_->stale(after);
    const auto bus = driver_->counters().bus_state;
    if (stale == sch.was_stale && bus == sch.last_bus && after < sch.next_status) return;
    if (stale && !sch.was_stale)
      AFFORD_LOG_WARN("wrench stale: no healthy sample for {:.1f} ms", driver_->age_s(after) * 1e3);
    if (!stale && sch.was_stale) AFFORD_LOG_INFO("wrench fresh again");
    if (bus != sch.last_bus) AFFORD_LOG_INFO("CAN bus state: {}", can::to_string(bus));
    sch.was_stale = stale;
    sch.last_bus = bus;
    publish_status(after);
    sch.next_status = after + sch.status_period;
  }

  static constexpr size_t kMaxLatencies = 10'000'000;  // a summary over 2.7 h at 1 kHz
  static constexpr int kDrainMs = 100;                 // answers still in flight at the end

  void open_socket() {
    can::SocketOptions so;
    if (kernel_filter_) so.filters.push_back({uint32_t{options_.base_id} << 4, 0x7F0, false});
    socket_.emplace(interface_, so);
  }

  void reconnect() {
    try {
      open_socket();
      driver_->set_bus(*socket_);
      driver_->mark_bus(can::BusState::unknown);
      ++reconnects_;
      AFFORD_LOG_INFO("CAN interface {} open again", interface_);
    } catch (const can::CanError& e) {
      note_error(e.what());
    }
  }

  void initialize() {
    try {
      driver_->initialize();
      const auto& i = driver_->info();
      AFFORD_LOG_INFO(
          "board 0x{:02X}: serial {}, firmware {}, calibration {} ({}, {}; {} / {} counts)",
          options_.base_id, i.serial, i.firmware.text(), i.calibration_index,
          ft::to_string(i.calibration.force_unit), ft::to_string(i.calibration.torque_unit),
          i.calibration.counts_per_force, i.calibration.counts_per_torque);
      last_good_ = Clock::now();
      if (tare_at_start_ && driver_->counters().initializations == 1)
        driver_->start_tare(tare_samples_);
    } catch (const ft::DriverError& e) {
      if (note_error(e.what())) AFFORD_LOG_WARN("{}", e.what());
    }
    check_bus_events();
  }

  void note_send_failure() {
    if (socket_ && !socket_->last_error().empty()) note_error("send: " + socket_->last_error());
  }

  // A lost interface (ENETDOWN, ENODEV) closes the socket; reconnect() opens it again.
  void check_bus_events() {
    if (!socket_ || driver_->counters().bus_state != can::BusState::down) return;
    AFFORD_LOG_WARN("CAN interface {} lost ({}): reconnecting every {} ms", interface_,
                    socket_->last_error(), reconnect_ms_);
    note_error("interface lost: " + socket_->last_error());
    socket_.reset();
  }

  // Records the last problem (the status keeps it after recovery, as a diagnosis); true when it
  // differs from the one before (log once per change, not per cycle).
  bool note_error(const std::string& e) {
    std::lock_guard lock(mutex_);
    if (e == last_error_) return false;
    last_error_ = e;
    return true;
  }

  afford::msg::FtTareReply tare(const afford::msg::FtTareRequest& r) {
    const int n = r.samples() > 0 ? static_cast<int>(r.samples()) : tare_samples_;
    std::unique_lock lock(mutex_);
    tare_requested_ = n;
    tare_done_ = false;
    const auto budget = std::chrono::duration<double>(2.0 * n / rate_hz_ + 1.0);
    if (!tare_cv_.wait_for(lock, budget, [&] { return tare_done_; }))
      throw std::runtime_error(
          fmt::format("tare of {} samples did not finish within {:.1f} s: is the sensor answering?",
                      n, budget.count()));
    afford::msg::FtTareReply rep;
    rep.bias(wrench_to_msg(tare_bias_));
    rep.samples(static_cast<uint32_t>(n));
    return rep;
  }

  void handle_tare_request() {
    std::lock_guard lock(mutex_);
    if (tare_requested_ > 0) {
      driver_->start_tare(tare_requested_);
      tare_requested_ = 0;
      tare_running_ = true;
    }
  }

  void finish_tare_if_done() {
    if (!tare_running_ || driver_->tare_pending()) return;
    std::lock_guard lock(mutex_);
    tare_running_ = false;
    tare_done_ = true;
    tare_bias_ = driver_->bias();
    AFFORD_LOG_INFO("tare: bias F = ({:.3f}, {:.3f}, {:.3f}) N, T = ({:.4f}, {:.4f}, {:.4f}) N m",
                    tare_bias_[0], tare_bias_[1], tare_bias_[2], tare_bias_[3], tare_bias_[4],
                    tare_bias_[5]);
    tare_cv_.notify_all();
  }

  void publish_status(Clock::time_point now) {
    const auto& c = driver_->counters();
    const auto& i = driver_->info();
    afford::msg::FtSensorStatus st;
    afford::msg::stamp(st.header(), ++status_seq_);
    st.header().frame_id(frame_id_);
    st.can_interface(interface_);
    st.base_id(options_.base_id);
    st.serial(i.serial);
    st.firmware(driver_->initialized() ? i.firmware.text() : "");
    st.calibration_index(i.calibration_index);
    st.force_unit(driver_->initialized() ? ft::to_string(i.calibration.force_unit) : "");
    st.torque_unit(driver_->initialized() ? ft::to_string(i.calibration.torque_unit) : "");
    st.initialized(driver_->initialized());
    st.stale(driver_->stale(now));
    const double age = driver_->age_s(now);
    st.age_ms(std::isfinite(age) ? age * 1e3 : -1.0);
    st.stale_after_ms(stale_after_ms_);
    st.poll_rate_hz(rate_hz_);
    const double dt = std::chrono::duration<double>(now - last_status_time_).count();
    st.sample_rate_hz(last_status_time_ != Clock::time_point{} && dt > 0
                          ? (c.samples - last_status_samples_) / dt
                          : 0.0);
    last_status_time_ = now;
    last_status_samples_ = c.samples;
    st.polls(c.polls);
    st.samples(c.samples);
    st.missing_answers(c.missing_answers);
    st.late_frames(c.late_frames);
    st.foreign_frames(c.foreign_frames);
    st.unknown_opcode(c.unknown_opcode);
    st.wrong_dlc(c.wrong_dlc);
    st.status_errors(c.status_errors);
    st.last_status_word(c.last_status);
    st.last_status_text(c.last_status ? ft::status_text(c.last_status) : "");
    st.send_failures(c.send_failures);
    st.bus_errors(c.bus_errors);
    st.reconnects(reconnects_);
    st.overruns(overruns_);
    st.initializations(c.initializations);
    st.bus_state(to_msg(c.bus_state));
    {
      std::lock_guard lock(mutex_);
      st.last_error(last_error_);
      st.tare_pending(tare_running_ || tare_requested_ > 0);
    }
    const auto [med, p99] = median_p99(window_latency_us_);
    window_latency_us_.clear();
    st.latency_median_us(med);
    st.latency_p99_us(p99);
    st.bias(wrench_to_msg(driver_->bias()));
    status_pub_.publish(st);
  }

  void write_summary(Clock::duration ran) {
    const auto& c = driver_->counters();
    auto lat = all_latency_us_;
    const auto [med, p99] = median_p99(lat);
    const double s = std::chrono::duration<double>(ran).count();
    const double polling_s =
        first_poll_ == Clock::time_point{}
            ? 0.0
            : std::chrono::duration<double>(polling_end_ - first_poll_).count();
    nlohmann::json j = {
        {"rate_hz", rate_hz_},
        {"duration_s", s},
        {"polling_s", polling_s},  // from the first poll (after start-up) to the loop's end
        {"polls", c.polls},
        {"samples", c.samples},
        {"sample_rate_hz", s > 0 ? c.samples / s : 0.0},
        {"missing_answers", c.missing_answers},
        {"outstanding", driver_->outstanding()},
        {"late_frames", c.late_frames},
        {"foreign_frames", c.foreign_frames},
        {"unknown_opcode", c.unknown_opcode},
        {"wrong_dlc", c.wrong_dlc},
        {"status_errors", c.status_errors},
        {"send_failures", c.send_failures},
        {"bus_errors", c.bus_errors},
        {"reconnects", reconnects_},
        {"overruns", overruns_},
        {"unpolled_periods", unpolled_},  // while the board was read again
        {"initializations", c.initializations},
        {"abandoned_polls", c.abandoned_polls},
        {"kernel_drops", socket_ ? socket_->stats().kernel_drops : 0},
        {"latency_median_us", med},
        {"latency_p99_us", p99},
        {"latency_samples", lat.size()}};
    AFFORD_LOG_INFO("summary: {}", j.dump());
    if (summary_file_.empty()) return;
    try {
      afford::files::write_atomically(summary_file_, j.dump(2) + "\n");
    } catch (const afford::files::FileError& e) {
      AFFORD_LOG_ERROR("the summary: {}", e.what());
    }
  }

  std::string interface_;
  ft::DriverOptions options_;
  double rate_hz_ = 1000, stale_after_ms_ = 5, reinit_after_ms_ = 20, low_pass_hz_ = 0;
  double status_rate_hz_ = 10, duration_s_ = 0;
  int tare_samples_ = 100, rt_priority_ = 0, reconnect_ms_ = 100;
  bool tare_at_start_ = false, kernel_filter_ = false;
  std::string frame_id_, summary_file_;
  std::chrono::nanoseconds period_{1'000'000};
  std::optional<can::Socket> socket_;
  std::unique_ptr<ft::FtDriver> driver_;
  afford::Publisher<afford::msg::WrenchStamped> wrench_pub_;
  afford::Publisher<afford::msg::FtSensorStatus> status_pub_;
  std::unique_ptr<afford::ServiceServer<afford::msg::FtTareRequest, afford::msg::FtTareReply>>
      tare_;
  std::vector<double> window_latency_us_, all_latency_us_;
  uint64_t status_seq_ = 0, reconnects_ = 0, last_status_samples_ = 0, overruns_ = 0, unpolled_ = 0;
  Clock::time_point last_status_time_{}, last_good_{}, first_poll_{}, polling_end_{};
  // Shared with the tare service's thread.
  std::mutex mutex_;
  std::condition_variable tare_cv_;
  int tare_requested_ = 0;
  bool tare_running_ = false, tare_done_ = false;
  ft::Vector6 tare_bias_ = ft::Vector6::Zero();
  std::string last_error_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(argc, argv, "afford-ft-driver",
                               "ATI Net CAN OEM force-torque sensor driver (SocketCAN)",
                               [] { return std::make_unique<FtDriverComponent>(); });
}
