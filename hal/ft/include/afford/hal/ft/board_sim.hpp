#pragma once
// A simulated ATI Net CAN OEM board: answers every request of the protocol from configurable
// calibrations, with gauges computed from the wrench it is given; faults (dropped, delayed,
// corrupted frames) for tests; scripted wrench profiles. No socket: afford-ft-sim puts it on a bus.
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <afford/core/random.hpp>
#include <afford/hal/ft/driver.hpp>
#include <afford/hal/ft/protocol.hpp>

namespace afford::hal::ft {

/// A board file or profile file is malformed (the message names file and line).
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BoardConfig {
  uint8_t base_id = kDefaultBaseId;
  std::string serial = "FT24092";
  FirmwareVersion firmware{2, 1, 57};
  std::vector<Calibration> calibrations{example_calibration()};
  /// Status bits the board reports in every gauge answer (a fault to test the driver with).
  uint16_t status = 0;

  /// A board file (docs/hal.md): serial, firmware, calibrations (matrix, counts, units).
  static BoardConfig load(const std::string& path);
};

struct BoardCounters {
  uint64_t requests = 0;   ///< valid requests of this board answered
  uint64_t foreign = 0;    ///< frames for other nodes, ignored
  uint64_t malformed = 0;  ///< frames with this board's id that are no valid request
  uint64_t saturated = 0;  ///< gauge answers with a gauge clipped to the int16 range
};

class BoardSim {
 public:
  explicit BoardSim(BoardConfig config);
  /// The answers to `request` when the transducer carries `wrench_si` ([F (N); T (N m)]);
  /// nothing for frames that are not requests of this board.
  std::vector<can::Frame> answer(const can::Frame& request, const Vector6& wrench_si);
  uint8_t active_calibration() const { return active_; }
  const BoardConfig& config() const { return config_; }
  const BoardCounters& counters() const { return counters_; }
  void set_status(uint16_t status) { config_.status = status; }

 private:
  BoardConfig config_;
  uint8_t active_ = 0;
  BoardCounters counters_;
};

/// Faults applied to the board's answers.
struct Faults {
  double drop = 0;     ///< probability that an answer frame is not sent
  double corrupt = 0;  ///< probability that it goes out with a wrong DLC or unknown opcode
  double delay = 0;    ///< probability that the answers to a request are held back...
  std::chrono::microseconds delay_by{0};  ///< ...by this long
  uint64_t seed = 1;
};

class FaultInjector {
 public:
  explicit FaultInjector(Faults f);
  /// Applies the faults to the answers of one request (in place); returns how long to wait
  /// before sending them.
  std::chrono::microseconds apply(std::vector<can::Frame>& frames);
  uint64_t dropped() const { return dropped_; }
  uint64_t corrupted() const { return corrupted_; }
  uint64_t delayed() const { return delayed_; }

 private:
  Faults faults_;
  uint64_t n_ = 0;
  uint64_t dropped_ = 0, corrupted_ = 0, delayed_ = 0;
};

/// A wrench over time: keyframes linearly interpolated, held after the last (or looped).
class WrenchProfile {
 public:
  struct Keyframe {
    double t_s;
    Vector6 wrench;
  };
  WrenchProfile() = default;
  WrenchProfile(std::vector<Keyframe> keyframes, bool loop);
  /// A profile file: `loop: bool`, `keyframes: [{t: s, wrench: [fx, fy, fz, tx, ty, tz]}, ...]`.
  static WrenchProfile load(const std::string& path);
  static WrenchProfile constant(const Vector6& w) { return WrenchProfile({{0.0, w}}, false); }
  Vector6 at(double t_s) const;

 private:
  std::vector<Keyframe> keys_;
  bool loop_ = false;
};

}  // namespace afford::hal::ft
