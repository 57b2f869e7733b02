#pragma once
// The ATI Net CAN OEM force-torque board's CAN protocol (docs/hal.md has the frame table and the
// sources it was checked against). Pure functions over can::Frame: no socket, no clock.
//
// Identifier = (base id << 4) | opcode, 11-bit frames; multi-byte values big-endian.
#include <array>
#include <cstdint>
#include <string>
#include <variant>

#include <Eigen/Core>

#include <afford/hal/can/frame.hpp>

namespace afford::hal::ft {

/// Base ids are 7 bits: the opcode takes the identifier's low 4 of 11 bits.
inline constexpr uint8_t kMaxBaseId = 0x7F;
/// Calibrations a board stores (set active calibration takes 0..15).
inline constexpr uint8_t kMaxCalibrations = 16;

enum class Opcode : uint8_t {
  gauges = 0x0,              ///< request: strain gauges; answer 1 of 2: status, SG0, SG2, SG4
  gauges_odd = 0x1,          ///< answer 2 of 2: SG1, SG3, SG5
  calibration_row = 0x2,     ///< request (row index); answer 1 of 3: row elements 0, 1
  calibration_row_b = 0x3,   ///< answer 2 of 3: elements 2, 3
  calibration_row_c = 0x4,   ///< answer 3 of 3: elements 4, 5
  serial = 0x5,              ///< request; answer: 8 ASCII characters
  active_calibration = 0x6,  ///< request (index); answer: the index, as acknowledgement
  counts = 0x7,              ///< request; answer: counts per force, counts per torque (int32)
  units = 0x8,               ///< request; answer: force unit code, torque unit code
  firmware = 0xF,            ///< request; answer: major, minor (uint8), build (uint16)
};
const char* to_string(Opcode op);

/// Strain-gauge readings SG0..SG5 in ADC counts.
using Gauges = std::array<int16_t, 6>;

/// The status word of gauge answers: 0 when healthy; every set bit is an error the board reports
/// (docs/hal.md). Bits the simulator can raise, named as the driver reports them.
namespace status_bit {
inline constexpr uint16_t kGaugeSaturated = 1u << 0;  ///< a gauge reached its ADC limit
inline constexpr uint16_t kCalibrationCrc = 1u << 1;  ///< stored calibration failed its check
inline constexpr uint16_t kSupplyFault = 1u << 2;     ///< excitation voltage out of range
inline constexpr uint16_t kTemperature = 1u << 3;     ///< board temperature out of range
inline constexpr uint16_t kWatchdog = 1u << 4;        ///< the board's watchdog reset it
/// The board's summary bit: set with any other error.
inline constexpr uint16_t kError = 1u << 15;
}  // namespace status_bit
/// "saturated|error": the names of the bits set in a status word.
std::string status_text(uint16_t status);

/// Force and torque unit codes of the board (ATI's codes; 0 is unused).
enum class ForceUnit : uint8_t { lbf = 1, newton = 2, klbf = 3, kilonewton = 4, kgf = 5, gf = 6 };
enum class TorqueUnit : uint8_t {
  lbf_in = 1,
  lbf_ft = 2,
  newton_metre = 3,
  newton_millimetre = 4,
  kgf_cm = 5,
  kilonewton_metre = 6
};
/// SI factor of a unit (newtons per unit; newton metres per unit). Throws for an unknown code.
double to_newton(ForceUnit u);
double to_newton_metre(TorqueUnit u);
const char* to_string(ForceUnit u);
const char* to_string(TorqueUnit u);

struct FirmwareVersion {
  uint8_t major = 0, minor = 0;
  uint16_t build = 0;
  std::string text() const;  ///< "2.1.57"
};

// --- Requests (driver -> board) ------------------------------------------------------------
can::Frame request_gauges(uint8_t base);
can::Frame request_calibration_row(uint8_t base, uint8_t row);
can::Frame request_serial(uint8_t base);
can::Frame request_set_active_calibration(uint8_t base, uint8_t index);
can::Frame request_counts(uint8_t base);
can::Frame request_units(uint8_t base);
can::Frame request_firmware(uint8_t base);

// --- Answers (board -> driver) -------------------------------------------------------------
struct GaugesEven {  ///< opcode 0x0 answer
  uint16_t status = 0;
  std::array<int16_t, 3> sg{};  ///< SG0, SG2, SG4
};
struct GaugesOdd {              ///< opcode 0x1 answer
  std::array<int16_t, 3> sg{};  ///< SG1, SG3, SG5
};
struct CalibrationPart {  ///< opcodes 0x2..0x4: two elements of the requested row
  uint8_t part = 0;       ///< 0, 1, 2: elements 2*part and 2*part+1
  std::array<float, 2> values{};
};
struct Serial {
  std::string text;  ///< up to 8 characters (trailing NULs dropped)
};
struct ActiveCalibration {
  uint8_t index = 0;
};
struct Counts {
  int32_t per_force = 0;
  int32_t per_torque = 0;
};
struct Units {
  uint8_t force = 0;  ///< ForceUnit code (unchecked here: Calibration checks it)
  uint8_t torque = 0;
};

/// Why a frame was not a valid answer of this board. foreign: another node's identifier.
enum class DecodeError { foreign, unknown_opcode, wrong_dlc, remote_frame };
const char* to_string(DecodeError e);

using Answer = std::variant<DecodeError, GaugesEven, GaugesOdd, CalibrationPart, Serial,
                            ActiveCalibration, Counts, Units, FirmwareVersion>;

can::Frame encode(uint8_t base, const GaugesEven& a);
can::Frame encode(uint8_t base, const GaugesOdd& a);
can::Frame encode(uint8_t base, const CalibrationPart& a);
can::Frame encode(uint8_t base, const Serial& a);
can::Frame encode(uint8_t base, const ActiveCalibration& a);
can::Frame encode(uint8_t base, const Counts& a);
can::Frame encode(uint8_t base, const Units& a);
can::Frame encode(uint8_t base, const FirmwareVersion& a);

/// Decodes a frame a board with this base id sent.
Answer decode_answer(uint8_t base, const can::Frame& f);

/// A request as the board sees it.
struct Request {
  Opcode op = Opcode::gauges;
  uint8_t argument = 0;  ///< row (calibration_row) or index (active_calibration)
};
using RequestOrError = std::variant<DecodeError, Request>;
RequestOrError decode_request(uint8_t base, const can::Frame& f);

/// Calibration of the board as the driver reads it: wrench = C * gauges / counts, in the board's
/// units, then converted to SI.
struct Calibration {
  Eigen::Matrix<double, 6, 6> matrix =
      Eigen::Matrix<double, 6, 6>::Zero();  ///< float32 on the wire
  int32_t counts_per_force = 1;
  int32_t counts_per_torque = 1;
  ForceUnit force_unit = ForceUnit::newton;
  TorqueUnit torque_unit = TorqueUnit::newton_metre;

  /// Throws std::invalid_argument naming the fault: non-finite matrix, singular matrix,
  /// counts <= 0.
  void check() const;
  /// Force (N) and torque (N m) from gauges: [F; T].
  Eigen::Matrix<double, 6, 1> wrench_si(const Gauges& g) const;
  /// The worst error per axis of wrench_si that rounding gauges to integers can cause (SI).
  Eigen::Matrix<double, 6, 1> quantisation_si() const;
  /// Gauges that give this wrench (the simulator's inverse), rounded; saturated is set when a
  /// gauge had to be clipped to the int16 range.
  Gauges gauges_for(const Eigen::Matrix<double, 6, 1>& wrench_si, bool* saturated) const;
};

/// A calibration the simulator ships and tests use: a six-gauge transducer (ATI Mini45-like
/// ranges: 580 N, 20 N m full scale at +-32767 counts) with cross-coupling.
Calibration example_calibration();

}  // namespace afford::hal::ft
