#include <afford/hal/ft/driver.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace afford::hal::ft {
namespace {

template <class T>
const T* as(const Answer& a) {
  return std::get_if<T>(&a);
}

}  // namespace

FtDriver::FtDriver(can::Bus& bus, DriverOptions options) : bus_(&bus), options_(options) {
  if (options_.base_id > kMaxBaseId)
    throw DriverError(fmt::format("base id 0x{:X} > 0x7F", options_.base_id));
  if (options_.calibration_index >= kMaxCalibrations)
    throw DriverError(fmt::format("calibration index {} > 15", options_.calibration_index));
}

std::optional<Answer> FtDriver::dispatch(const can::Event& e, bool poll_waiting) {
  if (const auto* err = std::get_if<can::ErrorEvent>(&e)) {
    if (err->kind != can::ErrorKind::lost_arbitration) {
      ++counters_.bus_errors;
      counters_.last_bus_error = err->kind;
    }
    counters_.bus_state = can::next_state(counters_.bus_state, err->kind);
    return std::nullopt;
  }
  const auto& f = std::get<can::Frame>(e);
  // Any frame received means the bus carries traffic again.
  if (counters_.bus_state == can::BusState::unknown ||
      counters_.bus_state == can::BusState::bus_off || counters_.bus_state == can::BusState::down)
    counters_.bus_state = can::BusState::active;
  Answer a = decode_answer(options_.base_id, f);
  if (const auto* d = as<DecodeError>(a)) {
    switch (*d) {
      case DecodeError::foreign:
        ++counters_.foreign_frames;
        break;
      case DecodeError::unknown_opcode:
        ++counters_.unknown_opcode;
        break;
      case DecodeError::wrong_dlc:
        ++counters_.wrong_dlc;
        break;
      case DecodeError::remote_frame:
        ++counters_.remote_frames;
        break;
    }
    return std::nullopt;
  }
  if (!poll_waiting && (as<GaugesEven>(a) || as<GaugesOdd>(a))) {
    ++counters_.late_frames;  // gauge answers outside polling (e.g. during start-up)
    return std::nullopt;
  }
  return a;
}

template <class Accept>
void FtDriver::exchange(const can::Frame& request, const std::string& what, Accept accept) {
  std::string why = "no answer";
  for (int attempt = 0; attempt < options_.query_attempts; ++attempt) {
    // Answers to an earlier request must not be taken for answers to this one.
    while (const auto ev = bus_->receive(std::chrono::nanoseconds::zero())) dispatch(*ev, false);
    const auto st = bus_->send(request);
    if (st != can::SendStatus::ok) {
      note_send_failure(st);
      why = fmt::format("send failed: {}", can::to_string(st));
      if (st == can::SendStatus::bus_down) break;
      continue;
    }
    const auto deadline = Clock::now() + options_.query_timeout;
    for (auto now = Clock::now(); now < deadline; now = Clock::now()) {
      const auto ev = bus_->receive(deadline - now);
      if (!ev) break;
      const auto a = dispatch(*ev, false);
      if (a && accept(*a)) return;
    }
    why = "no answer";
  }
  throw DriverError(fmt::format("board 0x{:02X}: reading {} failed after {} attempts ({})",
                                options_.base_id, what, options_.query_attempts, why));
}

template <class T>
T FtDriver::query(const can::Frame& request, const char* what) {
  T out{};
  exchange(request, what, [&](const Answer& a) {
    if (const T* t = as<T>(a)) {
      out = *t;
      return true;
    }
    return false;
  });
  return out;
}

// The answers to a calibration row do not say which row they are: when a request was repeated
// because its answers came late (a loaded host, a slow board), the late set of one row would be
// taken for the next row's and corrupt the matrix (seen under load: a wrench 6658 times off). The
// board answers in order, so an answer to a later request of another kind proves that every
// earlier answer has come (and been drained) or is lost. Fences alternate between two kinds, so a
// late answer to one fence cannot pass for the next one's.
void FtDriver::fence(int after_row) {
  const auto what = fmt::format("a fence after calibration row {}", after_row);
  if (after_row % 2 == 0)
    query<FirmwareVersion>(request_firmware(options_.base_id), what.c_str());
  else
    query<Serial>(request_serial(options_.base_id), what.c_str());
}

void FtDriver::initialize() {
  const uint8_t b = options_.base_id;
  BoardInfo info;
  info.firmware = query<FirmwareVersion>(request_firmware(b), "the firmware version");
  info.serial = query<Serial>(request_serial(b), "the serial number").text;
  const auto ack = query<ActiveCalibration>(
      request_set_active_calibration(b, options_.calibration_index), "the active calibration");
  if (ack.index != options_.calibration_index)
    throw DriverError(
        fmt::format("board 0x{:02X} (serial {}) did not activate calibration {} "
                    "(it answered {}): is there such a calibration?",
                    b, info.serial, options_.calibration_index, ack.index));
  info.calibration_index = ack.index;
  for (uint8_t row = 0; row < 6; ++row) {
    // A row comes in three frames (0x2, 0x3, 0x4); a request is repeated until all three came.
    bool got[3] = {false, false, false};
    exchange(request_calibration_row(b, row), fmt::format("calibration row {}", row),
             [&](const Answer& a) {
               const auto* p = as<CalibrationPart>(a);
               if (!p) return false;
               info.calibration.matrix(row, 2 * p->part) = p->values[0];
               info.calibration.matrix(row, 2 * p->part + 1) = p->values[1];
               got[p->part] = true;
               return got[0] && got[1] && got[2];
             });
    fence(row);
  }
  const auto counts = query<Counts>(request_counts(b), "counts per unit");
  info.calibration.counts_per_force = counts.per_force;
  info.calibration.counts_per_torque = counts.per_torque;
  const auto units = query<Units>(request_units(b), "the units");
  info.calibration.force_unit = static_cast<ForceUnit>(units.force);
  info.calibration.torque_unit = static_cast<TorqueUnit>(units.torque);
  try {
    info.calibration.check();
  } catch (const std::invalid_argument& e) {
    throw DriverError(fmt::format("board 0x{:02X} (serial {}), calibration {}: {}", b, info.serial,
                                  info.calibration_index, e.what()));
  }
  info_ = info;
  initialized_ = true;
  counters_.abandoned_polls += outstanding_.size();
  outstanding_.clear();
  pending_even_.reset();
  filter_primed_ = false;
  ++counters_.initializations;
}

bool FtDriver::request() {
  if (!initialized_) throw DriverError("request() before initialize()");
  ++counters_.polls;
  if (const auto st = bus_->send(request_gauges(options_.base_id)); st != can::SendStatus::ok) {
    note_send_failure(st);
    return false;
  }
  outstanding_.push_back(Clock::now());
  return true;
}

void FtDriver::expire(Clock::time_point now) {
  while (!outstanding_.empty() && now - outstanding_.front() > options_.answer_timeout) {
    outstanding_.pop_front();
    pending_even_.reset();  // answers come in order: a first half belonged to the oldest request
    ++counters_.missing_answers;
  }
}

bool FtDriver::on_gauges(const Answer& a, int64_t stamp_ns, Sample& out, bool& status_error) {
  status_error = false;
  const auto* even = as<GaugesEven>(a);
  const auto* odd = as<GaugesOdd>(a);
  if (!even && !odd) return false;
  if (outstanding_.empty()) {
    ++counters_.late_frames;
    return false;
  }
  if (even) {
    if (pending_even_) {  // the oldest request's second half never came
      outstanding_.pop_front();
      ++counters_.missing_answers;
      if (outstanding_.empty()) {
        ++counters_.late_frames;
        pending_even_.reset();
        return false;
      }
    }
    pending_even_ = *even;
    return false;
  }
  if (!pending_even_) {  // a second half without its first: that request is lost
    outstanding_.pop_front();
    ++counters_.missing_answers;
    return false;
  }
  const GaugesEven first = *pending_even_;
  pending_even_.reset();
  outstanding_.pop_front();
  if (first.status != 0) {
    ++counters_.status_errors;
    counters_.last_status = first.status;
    status_error = true;
    return false;
  }
  complete(first, *odd, stamp_ns, out);
  return true;
}

int FtDriver::service(Clock::time_point until, const SampleCallback& on_sample) {
  int n = 0;
  Sample s;
  for (;;) {
    const auto now = Clock::now();
    expire(now);
    const auto ev = bus_->receive(until > now ? until - now : Clock::duration::zero());
    if (!ev) {
      if (Clock::now() >= until) return n;
      continue;
    }
    const auto a = dispatch(*ev, true);
    if (!a) continue;
    bool status_error = false;
    if (on_gauges(*a, std::get<can::Frame>(*ev).stamp_ns, s, status_error)) {
      ++n;
      if (on_sample) on_sample(s);
    }
  }
}

FtDriver::PollResult FtDriver::poll(Clock::time_point deadline, Sample& out) {
  // Anything still in flight belongs to earlier polls: drop it first.
  while (const auto ev = bus_->receive(std::chrono::nanoseconds::zero())) dispatch(*ev, false);
  counters_.missing_answers += outstanding_.size();
  outstanding_.clear();
  pending_even_.reset();
  if (!request()) return PollResult::send_failed;
  for (auto now = Clock::now(); now < deadline && !outstanding_.empty(); now = Clock::now()) {
    const auto ev = bus_->receive(deadline - now);
    if (!ev) continue;
    const auto a = dispatch(*ev, true);
    if (!a) continue;
    bool status_error = false;
    if (on_gauges(*a, std::get<can::Frame>(*ev).stamp_ns, out, status_error))
      return PollResult::sample;
    if (status_error) return PollResult::status_error;
  }
  if (outstanding_.empty()) return PollResult::no_answer;  // lost halves were counted already
  outstanding_.clear();
  pending_even_.reset();
  ++counters_.missing_answers;
  return PollResult::no_answer;
}

void FtDriver::complete(const GaugesEven& even, const GaugesOdd& odd, int64_t stamp, Sample& out) {
  out.gauges = {even.sg[0], odd.sg[0], even.sg[1], odd.sg[1], even.sg[2], odd.sg[2]};
  out.status = even.status;
  out.stamp_ns = stamp;
  out.raw_si = info_.calibration.wrench_si(out.gauges);
  if (tare_left_ > 0) {
    tare_sum_ += out.raw_si;
    if (--tare_left_ == 0) {
      bias_ = tare_sum_ / tare_total_;
      filter_primed_ = false;
    }
  }
  const Vector6 biased = out.raw_si - bias_;
  if (!filter_primed_) {
    filtered_ = biased;
    filter_primed_ = true;
  } else {
    filtered_ += alpha_ * (biased - filtered_);
  }
  out.wrench_si = filtered_;
  ++counters_.samples;
  last_sample_ = Clock::now();
  have_sample_ = true;
}

void FtDriver::note_send_failure(can::SendStatus st) {
  ++counters_.send_failures;
  if (st == can::SendStatus::bus_down) counters_.bus_state = can::BusState::down;
}

void FtDriver::start_tare(int samples) {
  if (samples < 1) throw std::invalid_argument("tare needs at least 1 sample");
  tare_total_ = tare_left_ = samples;
  tare_sum_.setZero();
}

void FtDriver::set_low_pass(double cutoff_hz, double sample_rate_hz) {
  if (!(cutoff_hz >= 0) || !(sample_rate_hz > 0))
    throw std::invalid_argument("low-pass cutoff must be >= 0 and the sample rate > 0");
  // Exact discretisation of a first-order lag: alpha = 1 - exp(-2 pi fc / fs).
  alpha_ =
      cutoff_hz == 0 ? 1.0 : 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz / sample_rate_hz);
}

bool FtDriver::stale(Clock::time_point now) const {
  return !have_sample_ || now - last_sample_ > options_.stale_after;
}

double FtDriver::age_s(Clock::time_point now) const {
  if (!have_sample_) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(now - last_sample_).count();
}

}  // namespace afford::hal::ft
