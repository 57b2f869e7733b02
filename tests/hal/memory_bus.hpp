#pragma once
// A board on an in-memory bus, for the driver's tests without a socket: a request sent is
// answered at once by the real BoardSim (through its FaultInjector); tests can switch the board
// off, inject frames and error events, or hold answers back. Single-threaded and deterministic.
#include <deque>

#include <afford/hal/ft/board_sim.hpp>

namespace afford::hal::ft::testing {

class BoardOnMemoryBus final : public can::Bus {
 public:
  explicit BoardOnMemoryBus(BoardConfig config = {}, Faults faults = {})
      : board(std::move(config)), faults(faults) {}

  can::SendStatus send(const can::Frame& f) override {
    if (down) return can::SendStatus::bus_down;
    sent.push_back(f);
    if (!powered) return can::SendStatus::ok;
    auto answers = board.answer(f, wrench);
    faults.apply(answers);
    for (auto& a : answers) a.stamp_ns = ++clock_ns;
    if (lag_requests > 0) {  // this request's answers wait; the oldest waiting ones come now
      lagging.push_back(answers);
      if (static_cast<int>(lagging.size()) <= lag_requests) return can::SendStatus::ok;
      answers = lagging.front();
      lagging.pop_front();
    }
    for (auto& a : answers) {
      if (hold_answers)
        held.push_back(a);
      else
        rx.push_back(a);
    }
    return can::SendStatus::ok;
  }
  std::optional<can::Event> receive(std::chrono::nanoseconds) override {
    if (rx.empty()) return std::nullopt;
    auto e = rx.front();
    rx.pop_front();
    return e;
  }
  /// Delivers the answers held back (as if they came late).
  void release_held() {
    for (auto& h : held) rx.push_back(h);
    held.clear();
  }

  BoardSim board;
  FaultInjector faults;
  Vector6 wrench = Vector6::Zero();  ///< what the transducer carries
  bool powered = true;               ///< false: requests go unanswered
  bool down = false;                 ///< true: sends fail as on a downed interface
  bool hold_answers = false;
  /// > 0: the answers to a request come only when that many more requests were sent (a board or
  /// host so slow that every answer arrives after the driver gave up on it and asked again).
  int lag_requests = 0;
  std::deque<std::vector<can::Frame>> lagging;
  std::deque<can::Event> rx;
  std::vector<can::Frame> held, sent;
  int64_t clock_ns = 1'000'000'000;
};

}  // namespace afford::hal::ft::testing
