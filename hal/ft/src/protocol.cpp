#include <afford/hal/ft/protocol.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/LU>

namespace afford::hal::ft {
namespace {

uint32_t id_of(uint8_t base, Opcode op) {
  if (base > kMaxBaseId)
    throw std::invalid_argument(fmt::format("ATI base id 0x{:X} > 0x7F (7 bits)", base));
  return (uint32_t{base} << 4) | static_cast<uint8_t>(op);
}

can::Frame frame(uint8_t base, Opcode op, uint8_t dlc) {
  can::Frame f;
  f.id = id_of(base, op);
  f.dlc = dlc;
  return f;
}

void put16(can::Frame& f, int at, uint16_t v) {
  f.data[at] = static_cast<uint8_t>(v >> 8);
  f.data[at + 1] = static_cast<uint8_t>(v);
}
void put32(can::Frame& f, int at, uint32_t v) {
  for (int i = 0; i < 4; ++i) f.data[at + i] = static_cast<uint8_t>(v >> (24 - 8 * i));
}
uint16_t get16(const can::Frame& f, int at) {
  return static_cast<uint16_t>((f.data[at] << 8) | f.data[at + 1]);
}
uint32_t get32(const can::Frame& f, int at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | f.data[at + i];
  return v;
}

// Answer lengths by opcode; requests are 0 bytes except those with an argument (1 byte).
uint8_t answer_dlc(Opcode op) {
  switch (op) {
    case Opcode::gauges:
      return 8;
    case Opcode::gauges_odd:
      return 6;
    case Opcode::calibration_row:
    case Opcode::calibration_row_b:
    case Opcode::calibration_row_c:
      return 8;
    case Opcode::serial:
      return 8;
    case Opcode::active_calibration:
      return 1;
    case Opcode::counts:
      return 8;
    case Opcode::units:
      return 2;
    case Opcode::firmware:
      return 4;
  }
  return 0;
}

bool known_opcode(uint8_t op) {
  return op <= 0x8 || op == 0xF;
}

}  // namespace

const char* to_string(Opcode op) {
  switch (op) {
    case Opcode::gauges:
      return "gauges";
    case Opcode::gauges_odd:
      return "gauges_odd";
    case Opcode::calibration_row:
      return "calibration_row";
    case Opcode::calibration_row_b:
      return "calibration_row_b";
    case Opcode::calibration_row_c:
      return "calibration_row_c";
    case Opcode::serial:
      return "serial";
    case Opcode::active_calibration:
      return "active_calibration";
    case Opcode::counts:
      return "counts";
    case Opcode::units:
      return "units";
    case Opcode::firmware:
      return "firmware";
  }
  return "?";
}

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::foreign:
      return "foreign";
    case DecodeError::unknown_opcode:
      return "unknown_opcode";
    case DecodeError::wrong_dlc:
      return "wrong_dlc";
    case DecodeError::remote_frame:
      return "remote_frame";
  }
  return "?";
}

std::string status_text(uint16_t status) {
  static constexpr std::pair<uint16_t, const char*> kNames[] = {
      {status_bit::kGaugeSaturated, "gauge_saturated"},
      {status_bit::kCalibrationCrc, "calibration_crc"},
      {status_bit::kSupplyFault, "supply_fault"},
      {status_bit::kTemperature, "temperature"},
      {status_bit::kWatchdog, "watchdog"},
      {status_bit::kError, "error"}};
  std::string s;
  uint16_t rest = status;
  for (const auto& [bit, name] : kNames) {
    if (!(status & bit)) continue;
    if (!s.empty()) s += '|';
    s += name;
    rest &= static_cast<uint16_t>(~bit);
  }
  if (rest) s += fmt::format("{}bits 0x{:04X}", s.empty() ? "" : "|", rest);
  return s.empty() ? "ok" : s;
}

double to_newton(ForceUnit u) {
  switch (u) {
    case ForceUnit::lbf:
      return 4.4482216152605;  // exact, by definition of the pound-force
    case ForceUnit::newton:
      return 1.0;
    case ForceUnit::klbf:
      return 4448.2216152605;
    case ForceUnit::kilonewton:
      return 1000.0;
    case ForceUnit::kgf:
      return 9.80665;  // standard gravity, exact
    case ForceUnit::gf:
      return 9.80665e-3;
  }
  throw std::invalid_argument(fmt::format("unknown ATI force unit code {}", static_cast<int>(u)));
}

double to_newton_metre(TorqueUnit u) {
  switch (u) {
    case TorqueUnit::lbf_in:
      return 4.4482216152605 * 0.0254;
    case TorqueUnit::lbf_ft:
      return 4.4482216152605 * 0.3048;
    case TorqueUnit::newton_metre:
      return 1.0;
    case TorqueUnit::newton_millimetre:
      return 1e-3;
    case TorqueUnit::kgf_cm:
      return 9.80665e-2;
    case TorqueUnit::kilonewton_metre:
      return 1000.0;
  }
  throw std::invalid_argument(fmt::format("unknown ATI torque unit code {}", static_cast<int>(u)));
}

const char* to_string(ForceUnit u) {
  switch (u) {
    case ForceUnit::lbf:
      return "lbf";
    case ForceUnit::newton:
      return "N";
    case ForceUnit::klbf:
      return "klbf";
    case ForceUnit::kilonewton:
      return "kN";
    case ForceUnit::kgf:
      return "kgf";
    case ForceUnit::gf:
      return "gf";
  }
  return "?";
}

const char* to_string(TorqueUnit u) {
  switch (u) {
    case TorqueUnit::lbf_in:
      return "lbf-in";
    case TorqueUnit::lbf_ft:
      return "lbf-ft";
    case TorqueUnit::newton_metre:
      return "N-m";
    case TorqueUnit::newton_millimetre:
      return "N-mm";
    case TorqueUnit::kgf_cm:
      return "kgf-cm";
    case TorqueUnit::kilonewton_metre:
      return "kN-m";
  }
  return "?";
}

std::string FirmwareVersion::text() const {
  return fmt::format("{}.{}.{}", major, minor, build);
}

can::Frame request_gauges(uint8_t base) {
  return frame(base, Opcode::gauges, 0);
}
can::Frame request_calibration_row(uint8_t base, uint8_t row) {
  if (row > 5) throw std::invalid_argument(fmt::format("calibration row {} > 5", row));
  auto f = frame(base, Opcode::calibration_row, 1);
  f.data[0] = row;
  return f;
}
can::Frame request_serial(uint8_t base) {
  return frame(base, Opcode::serial, 0);
}
can::Frame request_set_active_calibration(uint8_t base, uint8_t index) {
  if (index >= kMaxCalibrations)
    throw std::invalid_argument(fmt::format("calibration index {} > 15", index));
  auto f = frame(base, Opcode::active_calibration, 1);
  f.data[0] = index;
  return f;
}
can::Frame request_counts(uint8_t base) {
  return frame(base, Opcode::counts, 0);
}
can::Frame request_units(uint8_t base) {
  return frame(base, Opcode::units, 0);
}
can::Frame request_firmware(uint8_t base) {
  return frame(base, Opcode::firmware, 0);
}

can::Frame encode(uint8_t base, const GaugesEven& a) {
  auto f = frame(base, Opcode::gauges, 8);
  put16(f, 0, a.status);
  for (int i = 0; i < 3; ++i) put16(f, 2 + 2 * i, static_cast<uint16_t>(a.sg[i]));
  return f;
}
can::Frame encode(uint8_t base, const GaugesOdd& a) {
  auto f = frame(base, Opcode::gauges_odd, 6);
  for (int i = 0; i < 3; ++i) put16(f, 2 * i, static_cast<uint16_t>(a.sg[i]));
  return f;
}
can::Frame encode(uint8_t base, const CalibrationPart& a) {
  if (a.part > 2) throw std::invalid_argument("calibration part > 2");
  auto f =
      frame(base, static_cast<Opcode>(static_cast<uint8_t>(Opcode::calibration_row) + a.part), 8);
  put32(f, 0, std::bit_cast<uint32_t>(a.values[0]));
  put32(f, 4, std::bit_cast<uint32_t>(a.values[1]));
  return f;
}
can::Frame encode(uint8_t base, const Serial& a) {
  if (a.text.size() > 8) throw std::invalid_argument("serial number longer than 8 characters");
  auto f = frame(base, Opcode::serial, 8);
  std::memcpy(f.data.data(), a.text.data(), a.text.size());
  return f;
}
can::Frame encode(uint8_t base, const ActiveCalibration& a) {
  auto f = frame(base, Opcode::active_calibration, 1);
  f.data[0] = a.index;
  return f;
}
can::Frame encode(uint8_t base, const Counts& a) {
  auto f = frame(base, Opcode::counts, 8);
  put32(f, 0, static_cast<uint32_t>(a.per_force));
  put32(f, 4, static_cast<uint32_t>(a.per_torque));
  return f;
}
can::Frame encode(uint8_t base, const Units& a) {
  auto f = frame(base, Opcode::units, 2);
  f.data[0] = a.force;
  f.data[1] = a.torque;
  return f;
}
can::Frame encode(uint8_t base, const FirmwareVersion& a) {
  auto f = frame(base, Opcode::firmware, 4);
  f.data[0] = a.major;
  f.data[1] = a.minor;
  put16(f, 2, a.build);
  return f;
}

Answer decode_answer(uint8_t base, const can::Frame& f) {
  if (f.extended || (f.id >> 4) != base) return DecodeError::foreign;
  if (f.rtr) return DecodeError::remote_frame;
  const uint8_t code = f.id & 0xF;
  if (!known_opcode(code)) return DecodeError::unknown_opcode;
  const auto op = static_cast<Opcode>(code);
  if (f.dlc != answer_dlc(op)) return DecodeError::wrong_dlc;
  switch (op) {
    case Opcode::gauges: {
      GaugesEven a;
      a.status = get16(f, 0);
      for (int i = 0; i < 3; ++i) a.sg[i] = static_cast<int16_t>(get16(f, 2 + 2 * i));
      return a;
    }
    case Opcode::gauges_odd: {
      GaugesOdd a;
      for (int i = 0; i < 3; ++i) a.sg[i] = static_cast<int16_t>(get16(f, 2 * i));
      return a;
    }
    case Opcode::calibration_row:
    case Opcode::calibration_row_b:
    case Opcode::calibration_row_c: {
      CalibrationPart a;
      a.part = static_cast<uint8_t>(code - static_cast<uint8_t>(Opcode::calibration_row));
      a.values[0] = std::bit_cast<float>(get32(f, 0));
      a.values[1] = std::bit_cast<float>(get32(f, 4));
      return a;
    }
    case Opcode::serial: {
      Serial a;
      a.text.assign(reinterpret_cast<const char*>(f.data.data()), 8);
      a.text.resize(std::strlen(a.text.c_str()));  // drop trailing NULs
      return a;
    }
    case Opcode::active_calibration:
      return ActiveCalibration{f.data[0]};
    case Opcode::counts:
      return Counts{static_cast<int32_t>(get32(f, 0)), static_cast<int32_t>(get32(f, 4))};
    case Opcode::units:
      return Units{f.data[0], f.data[1]};
    case Opcode::firmware:
      return FirmwareVersion{f.data[0], f.data[1], get16(f, 2)};
  }
  return DecodeError::unknown_opcode;
}

RequestOrError decode_request(uint8_t base, const can::Frame& f) {
  if (f.extended || (f.id >> 4) != base) return DecodeError::foreign;
  if (f.rtr) return DecodeError::remote_frame;
  const uint8_t code = f.id & 0xF;
  // Only these opcodes are requests; 0x1, 0x3, 0x4 exist only as answers.
  switch (code) {
    case 0x0:
    case 0x5:
    case 0x7:
    case 0x8:
    case 0xF:
      if (f.dlc != 0) return DecodeError::wrong_dlc;
      return Request{static_cast<Opcode>(code), 0};
    case 0x2:
      if (f.dlc != 1 || f.data[0] > 5) return DecodeError::wrong_dlc;
      return Request{Opcode::calibration_row, f.data[0]};
    case 0x6:
      if (f.dlc != 1 || f.data[0] >= kMaxCalibrations) return DecodeError::wrong_dlc;
      return Request{Opcode::active_calibration, f.data[0]};
    default:
      return DecodeError::unknown_opcode;
  }
}

void Calibration::check() const {
  if (!matrix.allFinite())
    throw std::invalid_argument("calibration matrix has NaN or infinite values");
  if (counts_per_force <= 0 || counts_per_torque <= 0)
    throw std::invalid_argument(
        fmt::format("counts per force / torque must be positive (got {} / {})", counts_per_force,
                    counts_per_torque));
  (void)to_newton(force_unit);
  (void)to_newton_metre(torque_unit);
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(matrix);
  if (lu.rank() < 6) throw std::invalid_argument("calibration matrix is singular");
}

Eigen::Matrix<double, 6, 1> Calibration::wrench_si(const Gauges& g) const {
  Eigen::Matrix<double, 6, 1> sg;
  for (int i = 0; i < 6; ++i) sg[i] = g[i];
  Eigen::Matrix<double, 6, 1> w = matrix * sg;
  w.head<3>() *= to_newton(force_unit) / counts_per_force;
  w.tail<3>() *= to_newton_metre(torque_unit) / counts_per_torque;
  return w;
}

Eigen::Matrix<double, 6, 1> Calibration::quantisation_si() const {
  // Each gauge is off by at most half a count: |dw_i| <= 0.5 sum_j |C_ij| / counts.
  Eigen::Matrix<double, 6, 1> q = 0.5 * matrix.cwiseAbs().rowwise().sum();
  q.head<3>() *= to_newton(force_unit) / counts_per_force;
  q.tail<3>() *= to_newton_metre(torque_unit) / counts_per_torque;
  return q;
}

Gauges Calibration::gauges_for(const Eigen::Matrix<double, 6, 1>& w_si, bool* saturated) const {
  Eigen::Matrix<double, 6, 1> raw = w_si;
  raw.head<3>() *= counts_per_force / to_newton(force_unit);
  raw.tail<3>() *= counts_per_torque / to_newton_metre(torque_unit);
  const Eigen::Matrix<double, 6, 1> sg = matrix.fullPivLu().solve(raw);
  Gauges g{};
  bool sat = false;
  for (int i = 0; i < 6; ++i) {
    double v = std::round(sg[i]);
    if (!std::isfinite(v) || v > 32767.0 || v < -32768.0) {
      sat = true;
      v = std::isfinite(v) ? std::clamp(v, -32768.0, 32767.0) : 0.0;
    }
    g[i] = static_cast<int16_t>(v);
  }
  if (saturated) *saturated = sat;
  return g;
}

Calibration example_calibration() {
  // Six gauges 60 deg apart; each wrench axis reads one Fourier mode of the ring (orthogonal rows,
  // a well-conditioned matrix), with 3 % cross-coupling as real transducers have. Row scales give
  // about 30000 counts at the Mini45's 580 N / 20 N m full scale with 1e6 counts per unit.
  constexpr double kForceScale = 6500.0, kTorqueScale = 220.0, kCoupling = 0.03;
  Calibration c;
  c.counts_per_force = 1'000'000;
  c.counts_per_torque = 1'000'000;
  for (int j = 0; j < 6; ++j) {
    const double a = j * std::numbers::pi / 3.0;
    const double alt = (j % 2 == 0) ? 1.0 : -1.0;
    c.matrix(0, j) = kForceScale * std::cos(a);
    c.matrix(1, j) = kForceScale * std::sin(a);
    c.matrix(2, j) = 0.5 * kForceScale;
    c.matrix(3, j) = kTorqueScale * std::cos(2 * a);
    c.matrix(4, j) = kTorqueScale * std::sin(2 * a);
    c.matrix(5, j) = 0.5 * kTorqueScale * alt;
  }
  Eigen::Matrix<double, 6, 6> coupling = Eigen::Matrix<double, 6, 6>::Identity();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      if (i != j) coupling(i, j) = kCoupling * (((i + 2 * j) % 3) - 1.0);
  c.matrix = (c.matrix.transpose() * coupling).transpose().eval();
  // As the board stores it: float32.
  c.matrix = c.matrix.cast<float>().cast<double>();
  return c;
}

}  // namespace afford::hal::ft
