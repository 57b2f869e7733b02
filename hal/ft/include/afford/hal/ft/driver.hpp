#pragma once
// The force-torque driver's logic over any can::Bus: start-up queries, polling, wrench, bias,
// low-pass filter, staleness and counters of everything that went wrong. No DDS, no threads: the
// afford-ft-driver process calls it from its poll loop, tests over an in-memory bus.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include <afford/hal/can/frame.hpp>
#include <afford/hal/ft/protocol.hpp>

namespace afford::hal::ft {

/// Start-up failed (no board answers, an answer is invalid, a calibration is unusable).
class DriverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Base id of the ATI boards in the wrists of ARMAR robots and the cob_forcetorque default.
inline constexpr uint8_t kDefaultBaseId = 0x20;

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct DriverOptions {
  uint8_t base_id = kDefaultBaseId;
  uint8_t calibration_index = 0;  ///< the board's calibration to activate at start
  /// How long a start-up query waits for its answer, and how often it is tried.
  std::chrono::milliseconds query_timeout{20};
  int query_attempts = 3;
  /// A sample older than this is stale (the "within 10 ms": 5 ms + one poll period).
  std::chrono::microseconds stale_after{5000};
  /// Polls are pipelined: a request whose answers have not come after this long is missing.
  /// Generous on purpose: a late pair still carries its own kernel timestamp, so it is good data;
  /// staleness (stale_after) is what tells the user that the stream paused.
  std::chrono::microseconds answer_timeout{20000};
};

struct BoardInfo {
  std::string serial;
  FirmwareVersion firmware;
  uint8_t calibration_index = 0;
  Calibration calibration;
};

struct Sample {
  Gauges gauges{};
  uint16_t status = 0;
  int64_t stamp_ns = 0;  ///< kernel receive time of the second answer frame (CLOCK_REALTIME)
  Vector6 raw_si = Vector6::Zero();     ///< [F (N); T (N m)] from the calibration
  Vector6 wrench_si = Vector6::Zero();  ///< raw minus bias, then low-pass filtered
};

/// The driver's counters (the status topic reports them but abandoned_polls; the summary all).
struct DriverCounters {
  uint64_t polls = 0;            ///< requests sent
  uint64_t samples = 0;          ///< complete, healthy answers
  uint64_t missing_answers = 0;  ///< polls without both answers within answer_timeout
  uint64_t late_frames = 0;      ///< gauge answers with no request outstanding
  uint64_t foreign_frames = 0;   ///< frames of other nodes (other identifiers)
  uint64_t unknown_opcode = 0;
  uint64_t wrong_dlc = 0;
  uint64_t remote_frames = 0;
  uint64_t status_errors = 0;  ///< answers whose status word had error bits (not published)
  uint64_t send_failures = 0;
  uint64_t bus_errors = 0;       ///< error events from the controller
  uint64_t initializations = 0;  ///< successful start-up sequences (> 1: re-initialised)
  /// Polls still outstanding when the board was read again: their answers, if they come, are
  /// late frames.
  uint64_t abandoned_polls = 0;
  uint16_t last_status = 0;  ///< last status word with error bits, 0 if none yet
  can::BusState bus_state = can::BusState::unknown;
  can::ErrorKind last_bus_error = can::ErrorKind::bus_error;
};

class FtDriver {
 public:
  using Clock = std::chrono::steady_clock;

  FtDriver(can::Bus& bus, DriverOptions options);

  /// Queries firmware, serial number, sets and reads the active calibration (6 rows), counts
  /// per unit and units. Throws DriverError naming the query that failed and why. Keeps the bias.
  void initialize();
  bool initialized() const { return initialized_; }
  const BoardInfo& info() const { return info_; }

  // Polling is pipelined, as the bus allows: request() sends a gauge request and returns at once;
  // service() handles what arrives until a time and calls back with each completed sample. Answers
  // pair with requests in order (the protocol has no sequence number); a sample's time is its
  // answer frame's kernel timestamp, so a late pair is still stamped right.
  using SampleCallback = std::function<void(const Sample&)>;
  /// Sends one gauge request; false when the send failed (counted).
  bool request();
  /// Handles bus events until `until`; returns the number of samples completed.
  int service(Clock::time_point until, const SampleCallback& on_sample);
  /// Requests outstanding (sent, not answered, not yet timed out).
  size_t outstanding() const { return outstanding_.size(); }

  enum class PollResult { sample, no_answer, status_error, send_failed };
  /// One request and its answers, synchronously: waits until `deadline` at most.
  PollResult poll(Clock::time_point deadline, Sample& out);

  /// Takes the mean of the next `samples` raw wrenches as the bias (software tare).
  void start_tare(int samples);
  bool tare_pending() const { return tare_left_ > 0; }
  const Vector6& bias() const { return bias_; }
  void set_bias(const Vector6& b) { bias_ = b; }

  /// First-order low-pass on the biased wrench; cutoff 0 turns it off.
  void set_low_pass(double cutoff_hz, double sample_rate_hz);

  /// True when the newest sample is older than options.stale_after (or none came yet).
  bool stale(Clock::time_point now) const;
  /// Seconds since the newest sample (infinity before the first).
  double age_s(Clock::time_point now) const;

  const DriverCounters& counters() const { return counters_; }
  /// Use another bus from now on (after reconnecting). Counters and bias stay.
  void set_bus(can::Bus& bus) { bus_ = &bus; }
  /// The bus state is no longer known (after a reconnect): until the next event says otherwise.
  void mark_bus(can::BusState s) { counters_.bus_state = s; }

 private:
  // Handles one event (counting bus errors, invalid and late frames); returns the decoded answer
  // of this board when the event is one the caller should see, else nullopt.
  std::optional<Answer> dispatch(const can::Event& e, bool poll_waiting);
  // Sends `request` (up to query_attempts times) until accept(answer) says the exchange is
  // complete; throws DriverError naming `what` otherwise.
  template <class Accept>
  void exchange(const can::Frame& request, const std::string& what, Accept accept);
  template <class T>
  T query(const can::Frame& request, const char* what);
  // Waits for an answer of another kind, so that no late calibration answer outlives its row.
  void fence(int after_row);
  void note_send_failure(can::SendStatus st);
  // Pairs gauge answers with outstanding requests; true (and `out` filled) when one completed.
  bool on_gauges(const Answer& a, int64_t stamp_ns, Sample& out, bool& status_error);
  void expire(Clock::time_point now);
  void complete(const GaugesEven& even, const GaugesOdd& odd, int64_t stamp_ns, Sample& out);

  can::Bus* bus_;
  DriverOptions options_;
  BoardInfo info_;
  bool initialized_ = false;
  DriverCounters counters_;
  Vector6 bias_ = Vector6::Zero();
  Vector6 tare_sum_ = Vector6::Zero();
  int tare_left_ = 0, tare_total_ = 0;
  double alpha_ = 1.0;  // low-pass gain; 1: off
  Vector6 filtered_ = Vector6::Zero();
  bool filter_primed_ = false;
  std::deque<Clock::time_point> outstanding_;  // send times of unanswered requests, oldest first
  std::optional<GaugesEven> pending_even_;     // first answer of the oldest request
  Clock::time_point last_sample_{};
  bool have_sample_ = false;
};

}  // namespace afford::hal::ft
