#pragma once
// A time-indexed buffer of robot states (issue 18, point 1): what the robot's state said at each
// stamp, so that a sensor sample (a cloud stamped when it was taken) is placed with the state at
// its own stamp, interpolated between the two states around it, as tf2's buffer does for frames.
// No DDS here: afford-perception and afford-affordances feed it from RobotState messages.
//
// Frames: W world, S stance (X_WS: the stance frame in the world). Times: ns of the publishers'
// clock (the messages' stamps).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afford::robot {

struct TimedState {
  int64_t t_ns = 0;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;  ///< joint positions, the model's order (rad or m)
};

struct StateBufferOptions {
  /// States older than the newest by more than this are dropped: 10 s of a 100 Hz state stream is
  /// 1000 states, and no sensor sample comes later than that.
  int64_t horizon_ns = 10'000'000'000;
  /// No interpolation across a larger gap: two states 0.2 s apart (20 periods of a 100 Hz stream)
  /// mean the stream stalled, and what the robot did in between is unknown.
  int64_t max_gap_ns = 200'000'000;
  /// A stamp at most this far outside [oldest, newest] takes the end state (a cloud stamped a few
  /// ms after the last state that arrived); 0: none.
  int64_t max_extrapolation_ns = 20'000'000;
};

class StateBuffer {
 public:
  explicit StateBuffer(StateBufferOptions options = {}) : options_(options) {}

  /// Adds a state (in any order; a second state of the same stamp replaces the first). Throws
  /// std::invalid_argument for a non-finite pose or q, or a q of another size than the states held.
  void add(TimedState s);
  /// The state at t: between the two states around t, q and X_WS's translation linearly and its
  /// rotation by slerp. nullopt when t lies outside the buffer (by more than
  /// max_extrapolation_ns) or between two states more than max_gap_ns apart; *why then says which.
  std::optional<TimedState> at(int64_t t_ns, std::string* why = nullptr) const;

  std::size_t size() const { return states_.size(); }
  bool empty() const { return states_.empty(); }
  int64_t oldest_ns() const { return states_.empty() ? 0 : states_.front().t_ns; }
  int64_t newest_ns() const { return states_.empty() ? 0 : states_.back().t_ns; }

 private:
  StateBufferOptions options_;
  std::deque<TimedState> states_;  // by stamp, oldest first
};

}  // namespace afford::robot
