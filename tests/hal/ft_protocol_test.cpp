// The ATI Net CAN OEM protocol, calibration maths, the CAN error frames, and the driver logic
// against the board simulator on an in-memory bus (no socket needed: tests/hal/ft_vcan_test.cpp
// runs the processes on real SocketCAN).
#include <linux/can/error.h>

#include <cmath>

#include <gtest/gtest.h>

#include <afford/core/random.hpp>
#include <afford/hal/ft/board_sim.hpp>
#include <afford/hal/ft/driver.hpp>

#include "memory_bus.hpp"
#include "test_support.hpp"

namespace {

namespace can = afford::hal::can;
namespace ft = afford::hal::ft;
using ft::testing::BoardOnMemoryBus;
using Clock = std::chrono::steady_clock;
constexpr uint8_t kBase = 0x20;

std::vector<uint8_t> bytes(const can::Frame& f) {
  return {f.data.begin(), f.data.begin() + f.dlc};
}

TEST(FtProtocol, RequestsHaveTheOpcodeInTheLowNibble) {
  EXPECT_EQ(ft::request_gauges(kBase).id, 0x200u);
  EXPECT_EQ(ft::request_gauges(kBase).dlc, 0);
  const auto row = ft::request_calibration_row(kBase, 3);
  EXPECT_EQ(row.id, 0x202u);
  EXPECT_EQ(bytes(row), std::vector<uint8_t>{3});
  EXPECT_EQ(ft::request_serial(kBase).id, 0x205u);
  const auto act = ft::request_set_active_calibration(kBase, 7);
  EXPECT_EQ(act.id, 0x206u);
  EXPECT_EQ(bytes(act), std::vector<uint8_t>{7});
  EXPECT_EQ(ft::request_counts(kBase).id, 0x207u);
  EXPECT_EQ(ft::request_units(kBase).id, 0x208u);
  EXPECT_EQ(ft::request_firmware(0x7F).id, 0x7FFu);
  EXPECT_THROW(ft::request_gauges(0x80), std::invalid_argument);
  EXPECT_THROW(ft::request_calibration_row(kBase, 6), std::invalid_argument);
  EXPECT_THROW(ft::request_set_active_calibration(kBase, 16), std::invalid_argument);
}

TEST(FtProtocol, EveryAnswerEncodesBigEndianAndDecodesBack) {
  const ft::GaugesEven even{0x8001, {-2, 300, 32767}};
  auto f = ft::encode(kBase, even);
  EXPECT_EQ(f.id, 0x200u);
  EXPECT_EQ(bytes(f), (std::vector<uint8_t>{0x80, 0x01, 0xFF, 0xFE, 0x01, 0x2C, 0x7F, 0xFF}));
  auto a = ft::decode_answer(kBase, f);
  ASSERT_TRUE(std::holds_alternative<ft::GaugesEven>(a));
  EXPECT_EQ(std::get<ft::GaugesEven>(a).status, 0x8001);
  EXPECT_EQ(std::get<ft::GaugesEven>(a).sg, even.sg);

  f = ft::encode(kBase, ft::GaugesOdd{{-32768, 1, -1}});
  EXPECT_EQ(f.id, 0x201u);
  EXPECT_EQ(bytes(f), (std::vector<uint8_t>{0x80, 0x00, 0x00, 0x01, 0xFF, 0xFF}));
  a = ft::decode_answer(kBase, f);
  EXPECT_EQ(std::get<ft::GaugesOdd>(a).sg, (std::array<int16_t, 3>{-32768, 1, -1}));

  for (uint8_t part = 0; part < 3; ++part) {
    f = ft::encode(kBase, ft::CalibrationPart{part, {1.5f, -2.0f}});
    EXPECT_EQ(f.id, 0x202u + part);
    // 1.5f = 0x3FC00000, -2.0f = 0xC0000000
    EXPECT_EQ(bytes(f), (std::vector<uint8_t>{0x3F, 0xC0, 0, 0, 0xC0, 0, 0, 0}));
    a = ft::decode_answer(kBase, f);
    EXPECT_EQ(std::get<ft::CalibrationPart>(a).part, part);
    EXPECT_EQ(std::get<ft::CalibrationPart>(a).values, (std::array<float, 2>{1.5f, -2.0f}));
  }

  f = ft::encode(kBase, ft::Serial{"FT24092"});
  EXPECT_EQ(f.id, 0x205u);
  EXPECT_EQ(bytes(f), (std::vector<uint8_t>{'F', 'T', '2', '4', '0', '9', '2', 0}));
  EXPECT_EQ(std::get<ft::Serial>(ft::decode_answer(kBase, f)).text, "FT24092");
  f = ft::encode(kBase, ft::Serial{"ABCDEFGH"});
  EXPECT_EQ(std::get<ft::Serial>(ft::decode_answer(kBase, f)).text, "ABCDEFGH");
  EXPECT_THROW(ft::encode(kBase, ft::Serial{"ABCDEFGHI"}), std::invalid_argument);

  f = ft::encode(kBase, ft::ActiveCalibration{5});
  EXPECT_EQ(f.id, 0x206u);
  EXPECT_EQ(bytes(f), std::vector<uint8_t>{5});
  EXPECT_EQ(std::get<ft::ActiveCalibration>(ft::decode_answer(kBase, f)).index, 5);

  f = ft::encode(kBase, ft::Counts{1000000, -2});
  EXPECT_EQ(f.id, 0x207u);
  EXPECT_EQ(bytes(f), (std::vector<uint8_t>{0x00, 0x0F, 0x42, 0x40, 0xFF, 0xFF, 0xFF, 0xFE}));
  const auto c = std::get<ft::Counts>(ft::decode_answer(kBase, f));
  EXPECT_EQ(c.per_force, 1000000);
  EXPECT_EQ(c.per_torque, -2);

  f = ft::encode(kBase, ft::Units{2, 3});
  EXPECT_EQ(f.id, 0x208u);
  EXPECT_EQ(bytes(f), (std::vector<uint8_t>{2, 3}));
  EXPECT_EQ(std::get<ft::Units>(ft::decode_answer(kBase, f)).torque, 3);

  f = ft::encode(kBase, ft::FirmwareVersion{2, 1, 57});
  EXPECT_EQ(f.id, 0x20Fu);
  EXPECT_EQ(bytes(f), (std::vector<uint8_t>{2, 1, 0, 57}));
  EXPECT_EQ(std::get<ft::FirmwareVersion>(ft::decode_answer(kBase, f)).text(), "2.1.57");
}

TEST(FtProtocol, FramesThatAreNoValidAnswerAreClassified) {
  auto err = [](const ft::Answer& a) { return std::get<ft::DecodeError>(a); };
  auto f = ft::encode(kBase, ft::GaugesOdd{});
  EXPECT_EQ(err(ft::decode_answer(0x21, f)), ft::DecodeError::foreign);
  f.extended = true;
  EXPECT_EQ(err(ft::decode_answer(kBase, f)), ft::DecodeError::foreign);
  f = ft::encode(kBase, ft::GaugesOdd{});
  f.dlc = 8;
  EXPECT_EQ(err(ft::decode_answer(kBase, f)), ft::DecodeError::wrong_dlc);
  f.dlc = 0;
  EXPECT_EQ(err(ft::decode_answer(kBase, f)), ft::DecodeError::wrong_dlc);
  for (uint32_t op = 0x9; op <= 0xE; ++op) {
    can::Frame u;
    u.id = 0x200 | op;
    u.dlc = 8;
    EXPECT_EQ(err(ft::decode_answer(kBase, u)), ft::DecodeError::unknown_opcode) << op;
  }
  f = ft::encode(kBase, ft::Units{2, 3});
  f.rtr = true;
  EXPECT_EQ(err(ft::decode_answer(kBase, f)), ft::DecodeError::remote_frame);
}

TEST(FtProtocol, BoardSideDecodesRequestsOnly) {
  auto req = [](const can::Frame& f) {
    return std::get<ft::Request>(ft::decode_request(kBase, f));
  };
  EXPECT_EQ(req(ft::request_gauges(kBase)).op, ft::Opcode::gauges);
  EXPECT_EQ(req(ft::request_calibration_row(kBase, 5)).argument, 5);
  EXPECT_EQ(req(ft::request_set_active_calibration(kBase, 2)).op, ft::Opcode::active_calibration);
  // An answer frame (0x0 with 8 bytes) is not a request; 0x1 exists only as an answer.
  auto bad = [](const can::Frame& f) {
    return std::get<ft::DecodeError>(ft::decode_request(kBase, f));
  };
  EXPECT_EQ(bad(ft::encode(kBase, ft::GaugesEven{})), ft::DecodeError::wrong_dlc);
  EXPECT_EQ(bad(ft::encode(kBase, ft::GaugesOdd{})), ft::DecodeError::unknown_opcode);
  auto row = ft::request_calibration_row(kBase, 1);
  row.data[0] = 6;
  EXPECT_EQ(bad(row), ft::DecodeError::wrong_dlc);
  EXPECT_EQ(bad(ft::request_gauges(0x21)), ft::DecodeError::foreign);
}

TEST(FtProtocol, StatusBitsByName) {
  EXPECT_EQ(ft::status_text(0), "ok");
  EXPECT_EQ(ft::status_text(ft::status_bit::kGaugeSaturated | ft::status_bit::kError),
            "gauge_saturated|error");
  EXPECT_EQ(ft::status_text(ft::status_bit::kWatchdog | 0x0100), "watchdog|bits 0x0100");
}

// A case small enough to do by hand: C = I with C01 = 2 and C50 = -1, 10 counts per N,
// 100 counts per N m; gauges (10, 20, 30, 40, 50, 60):
//   C g = (10 + 2*20, 20, 30, 40, 50, 60 - 10) = (50, 20, 30, 40, 50, 50)
//   F = (5, 2, 3) N, T = (0.4, 0.5, 0.5) N m.
ft::Calibration hand_calibration() {
  ft::Calibration c;
  c.matrix.setIdentity();
  c.matrix(0, 1) = 2;
  c.matrix(5, 0) = -1;
  c.counts_per_force = 10;
  c.counts_per_torque = 100;
  return c;
}

TEST(FtCalibration, HandComputedWrench) {
  auto c = hand_calibration();
  const ft::Gauges g{10, 20, 30, 40, 50, 60};
  const auto w = c.wrench_si(g);
  const std::array<double, 6> expected{5, 2, 3, 0.4, 0.5, 0.5};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(w[i], expected[i], 1e-12) << i;
  // In pounds-force and pound-force inches: the same counts are 4.448... N and 0.1129... N m each.
  c.force_unit = ft::ForceUnit::lbf;
  c.torque_unit = ft::TorqueUnit::lbf_in;
  const auto w2 = c.wrench_si(g);
  EXPECT_NEAR(w2[0], 5 * 4.4482216152605, 1e-9);
  EXPECT_NEAR(w2[3], 0.4 * 0.11298482902761670, 1e-12);
  // The quantisation bound: row 0 sums |1| + |2| = 3 -> 0.5 * 3 / 10 = 0.15 N.
  const auto q = hand_calibration().quantisation_si();
  EXPECT_NEAR(q[0], 0.15, 1e-12);
  EXPECT_NEAR(q[1], 0.05, 1e-12);
  EXPECT_NEAR(q[5], 0.5 * 2 / 100.0, 1e-12);
}

TEST(FtCalibration, InverseRoundTripsWithinQuantisation) {
  const auto c = ft::example_calibration();
  ASSERT_NO_THROW(c.check());
  const auto q = c.quantisation_si();
  // About 13 mN and 0.5 mN m: the figures docs/hal.md quotes.
  EXPECT_LT(q.head<3>().maxCoeff(), 0.02);
  EXPECT_LT(q.tail<3>().maxCoeff(), 0.001);
  for (uint64_t i = 0; i < 200; ++i) {
    auto rng = afford::SplitMix64::for_item(7, i);
    ft::Vector6 w;
    for (int k = 0; k < 6; ++k)
      w[k] = (k < 3 ? 100.0 : 3.0) * (2 * rng.uniform() - 1);  // within range on all axes at once
    bool saturated = true;
    const auto g = c.gauges_for(w, &saturated);
    EXPECT_FALSE(saturated);
    const auto back = c.wrench_si(g);
    for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(back[k] - w[k]), q[k] * (1 + 1e-9)) << k;
  }
  bool saturated = false;
  ft::Vector6 huge = ft::Vector6::Zero();
  huge[2] = 5000;  // far over the 580 N range
  c.gauges_for(huge, &saturated);
  EXPECT_TRUE(saturated);
}

TEST(FtCalibration, UnusableCalibrationsAreRefusedByName) {
  using afford::testing::expect_throw_with;
  auto c = hand_calibration();
  c.matrix(2, 2) = std::nan("");
  expect_throw_with<std::invalid_argument>([&] { c.check(); }, {"NaN"});
  c = hand_calibration();
  c.matrix.row(3).setZero();
  expect_throw_with<std::invalid_argument>([&] { c.check(); }, {"singular"});
  c = hand_calibration();
  c.counts_per_torque = 0;
  expect_throw_with<std::invalid_argument>([&] { c.check(); }, {"counts"});
  c = hand_calibration();
  c.force_unit = static_cast<ft::ForceUnit>(9);
  expect_throw_with<std::invalid_argument>([&] { c.check(); }, {"force unit code 9"});
}

TEST(CanErrorFrames, DecodeIntoTypedEvents) {
  std::array<uint8_t, 8> d{};
  auto ev = can::decode_error_frame(CAN_ERR_BUSOFF, d, 5);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, can::ErrorKind::bus_off);
  EXPECT_EQ(ev[0].stamp_ns, 5);
  d[1] = CAN_ERR_CRTL_TX_PASSIVE;
  d[6] = 130;
  d[7] = 4;
  ev = can::decode_error_frame(CAN_ERR_CRTL | CAN_ERR_CNT | CAN_ERR_ACK, d, 0);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, can::ErrorKind::controller_passive);
  EXPECT_EQ(ev[0].tx_errors, 130);
  EXPECT_EQ(ev[0].rx_errors, 4);
  EXPECT_EQ(ev[1].kind, can::ErrorKind::no_ack);
  EXPECT_EQ(can::decode_error_frame(CAN_ERR_RESTARTED, {}, 0).at(0).kind,
            can::ErrorKind::restarted);

  auto s = can::BusState::active;
  s = can::next_state(s, can::ErrorKind::controller_warning);
  EXPECT_EQ(s, can::BusState::warning);
  s = can::next_state(s, can::ErrorKind::controller_passive);
  EXPECT_EQ(s, can::BusState::passive);
  s = can::next_state(s, can::ErrorKind::controller_warning);  // passive is worse: stays
  EXPECT_EQ(s, can::BusState::passive);
  s = can::next_state(s, can::ErrorKind::bus_off);
  EXPECT_EQ(s, can::BusState::bus_off);
  s = can::next_state(s, can::ErrorKind::no_ack);
  EXPECT_EQ(s, can::BusState::bus_off);
  s = can::next_state(s, can::ErrorKind::restarted);
  EXPECT_EQ(s, can::BusState::active);
  EXPECT_EQ(can::to_string(can::Frame{0x123, false, false, 2, {0xDE, 0xAD}, 0}), "123#DEAD");
}

ft::Vector6 test_wrench() {
  ft::Vector6 w;
  w << 12.5, -3.25, -40.0, 0.75, -0.2, 0.05;
  return w;
}

void expect_within(const ft::Vector6& got, const ft::Vector6& want, const ft::Vector6& tol) {
  for (int i = 0; i < 6; ++i)
    EXPECT_LE(std::abs(got[i] - want[i]), tol[i] * (1 + 1e-6)) << "axis " << i;
}

TEST(FtDriver, ReadsTheBoardAndTurnsGaugesIntoTheWrench) {
  BoardOnMemoryBus bus;
  bus.wrench = test_wrench();
  ft::FtDriver d(bus, {});
  d.initialize();
  EXPECT_EQ(d.info().serial, "FT24092");
  EXPECT_EQ(d.info().firmware.text(), "2.1.57");
  EXPECT_EQ(d.info().calibration.matrix, ft::example_calibration().matrix);
  EXPECT_EQ(d.info().calibration.counts_per_force, 1000000);
  ft::Sample s;
  ASSERT_EQ(d.poll(Clock::now() + std::chrono::milliseconds(1), s),
            ft::FtDriver::PollResult::sample);
  const auto q = ft::example_calibration().quantisation_si();
  expect_within(s.wrench_si, bus.wrench, q);
  EXPECT_GT(s.stamp_ns, 0);
  EXPECT_FALSE(d.stale(Clock::now()));
  EXPECT_TRUE(d.stale(Clock::now() + std::chrono::milliseconds(6)));
  EXPECT_EQ(d.counters().polls, 1u);
  EXPECT_EQ(d.counters().samples, 1u);
}

// Every answer comes after the driver gave up on it and asked again (a loaded host: seen in the
// vcan VM under stress-ng, where a late row made the wrench 6658 times off). The answers to a
// calibration row do not name the row, so without the driver's fences the second request's late
// answers to row r would be taken for row r + 1's.
TEST(FtDriver, LateCalibrationAnswersAreNotTakenForTheNextRow) {
  BoardOnMemoryBus bus;
  bus.lag_requests = 1;
  bus.wrench = test_wrench();
  ft::DriverOptions o;
  o.query_timeout = std::chrono::milliseconds(2);
  ft::FtDriver d(bus, o);
  d.initialize();
  EXPECT_EQ(d.info().calibration.matrix, ft::example_calibration().matrix);
  EXPECT_EQ(d.info().serial, "FT24092");
}

TEST(FtDriver, SecondCalibrationAndUnitsOfTheBoard) {
  ft::BoardConfig cfg;
  auto c2 = hand_calibration();
  c2.force_unit = ft::ForceUnit::lbf;
  cfg.calibrations.push_back(c2);
  BoardOnMemoryBus bus(cfg);
  bus.wrench << 1, 2, 3, 0.1, 0.2, 0.3;
  ft::DriverOptions o;
  o.calibration_index = 1;
  ft::FtDriver d(bus, o);
  d.initialize();
  EXPECT_EQ(d.info().calibration_index, 1);
  EXPECT_EQ(d.info().calibration.force_unit, ft::ForceUnit::lbf);
  ft::Sample s;
  ASSERT_EQ(d.poll(Clock::now() + std::chrono::milliseconds(1), s),
            ft::FtDriver::PollResult::sample);
  expect_within(s.wrench_si, bus.wrench, c2.quantisation_si());
  // Calibration 2 does not exist: the board acknowledges the one still active, and the driver says
  // so.
  o.calibration_index = 2;
  ft::FtDriver d2(bus, o);
  afford::testing::expect_throw_with<ft::DriverError>([&] { d2.initialize(); },
                                                      {"did not activate calibration 2"});
}

TEST(FtDriver, TareMakesTheCurrentLoadZero) {
  BoardOnMemoryBus bus;
  bus.wrench = test_wrench();
  ft::FtDriver d(bus, {});
  d.initialize();
  d.start_tare(10);
  ft::Sample s;
  for (int i = 0; i < 10; ++i) d.poll(Clock::now() + std::chrono::milliseconds(1), s);
  EXPECT_FALSE(d.tare_pending());
  const auto q = ft::example_calibration().quantisation_si();
  expect_within(d.bias(), bus.wrench, q);
  ft::Vector6 delta;
  delta << 1, 0, -2, 0, 0.1, 0;
  bus.wrench += delta;
  d.poll(Clock::now() + std::chrono::milliseconds(1), s);
  expect_within(s.wrench_si, delta, 2 * q);
  expect_within(s.raw_si, bus.wrench, q);
}

TEST(FtDriver, LowPassIsAFirstOrderLag) {
  BoardOnMemoryBus bus;
  ft::FtDriver d(bus, {});
  d.initialize();
  d.set_low_pass(10.0, 1000.0);
  ft::Sample s;
  d.poll(Clock::now() + std::chrono::milliseconds(1), s);  // primes the filter at 0
  bus.wrench[2] = -100;
  d.poll(Clock::now() + std::chrono::milliseconds(1), s);
  const double alpha = 1 - std::exp(-2 * M_PI * 10.0 / 1000.0);
  EXPECT_NEAR(s.wrench_si[2], -100 * alpha, 0.02);
  for (int i = 0; i < 1000; ++i) d.poll(Clock::now() + std::chrono::milliseconds(1), s);
  EXPECT_NEAR(s.wrench_si[2], -100, 0.02);
}

TEST(FtDriver, SilentBoardIsCountedAndStale) {
  BoardOnMemoryBus bus;
  ft::FtDriver d(bus, {});
  d.initialize();
  ft::Sample s;
  ASSERT_EQ(d.poll(Clock::now() + std::chrono::milliseconds(1), s),
            ft::FtDriver::PollResult::sample);
  bus.powered = false;
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(d.poll(Clock::now(), s), ft::FtDriver::PollResult::no_answer);
  EXPECT_EQ(d.counters().missing_answers, 3u);
  EXPECT_TRUE(d.stale(Clock::now() + std::chrono::milliseconds(6)));
  // It comes back: polling and (after a reboot) initialising work again.
  bus.powered = true;
  EXPECT_EQ(d.poll(Clock::now() + std::chrono::milliseconds(1), s),
            ft::FtDriver::PollResult::sample);
  d.initialize();
  EXPECT_EQ(d.counters().initializations, 2u);
}

TEST(FtDriver, NoBoardAtStartIsAClearError) {
  BoardOnMemoryBus bus;
  bus.powered = false;
  ft::DriverOptions o;
  o.query_timeout = std::chrono::milliseconds(1);
  ft::FtDriver d(bus, o);
  afford::testing::expect_throw_with<ft::DriverError>([&] { d.initialize(); },
                                                      {"board 0x20", "firmware", "3 attempts"});
  EXPECT_FALSE(d.initialized());
  bus.down = true;
  afford::testing::expect_throw_with<ft::DriverError>([&] { d.initialize(); }, {"bus_down"});
  EXPECT_EQ(d.counters().bus_state, can::BusState::down);
}

TEST(FtDriver, CorruptForeignAndLateFramesAreCountedNotUsed) {
  ft::Faults f;
  f.corrupt = 0.3;
  f.seed = 3;
  BoardOnMemoryBus bus({}, f);
  bus.wrench = test_wrench();
  ft::DriverOptions o;
  o.query_attempts = 50;  // start-up survives the corruption by retrying
  o.query_timeout = std::chrono::milliseconds(1);
  ft::FtDriver d(bus, o);
  d.initialize();
  const auto q = ft::example_calibration().quantisation_si();
  ft::Sample s;
  int samples = 0;
  for (int i = 0; i < 500; ++i) {
    can::Frame foreign;
    foreign.id = 0x123;
    foreign.dlc = 8;
    bus.rx.push_back(foreign);
    if (d.poll(Clock::now() + std::chrono::microseconds(200), s) ==
        ft::FtDriver::PollResult::sample) {
      ++samples;
      expect_within(s.wrench_si, bus.wrench, q);  // a corrupted frame never makes a wrong wrench
    }
  }
  const auto& c = d.counters();
  EXPECT_GE(c.foreign_frames, 500u);
  EXPECT_GT(c.wrong_dlc, 0u);
  EXPECT_GT(c.unknown_opcode, 0u);
  EXPECT_EQ(c.samples, static_cast<uint64_t>(samples));
  EXPECT_EQ(c.missing_answers + c.samples, 500u);
  // About 0.7^2 of the polls get both answers intact.
  EXPECT_NEAR(samples / 500.0, 0.49, 0.1);

  // Answers that come after their poll gave up are counted as late, not taken for the next poll.
  BoardOnMemoryBus slow;
  ft::FtDriver d2(slow, {});
  d2.initialize();
  slow.hold_answers = true;
  EXPECT_EQ(d2.poll(Clock::now(), s), ft::FtDriver::PollResult::no_answer);
  slow.release_held();
  slow.hold_answers = false;
  EXPECT_EQ(d2.poll(Clock::now() + std::chrono::milliseconds(1), s),
            ft::FtDriver::PollResult::sample);
  EXPECT_EQ(d2.counters().late_frames, 2u);
}

TEST(FtDriver, PipelinedPollsPairAnswersInOrderAndTimeOut) {
  BoardOnMemoryBus bus;
  bus.wrench = test_wrench();
  ft::DriverOptions o;
  o.answer_timeout = std::chrono::milliseconds(50);
  ft::FtDriver d(bus, o);
  d.initialize();
  bus.hold_answers = true;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(d.request());
  EXPECT_EQ(d.outstanding(), 3u);
  bus.release_held();
  // The second answer of the middle request is lost on the way.
  bus.rx.erase(bus.rx.begin() + 3);
  std::vector<ft::Sample> got;
  d.service(Clock::now() + std::chrono::milliseconds(1),
            [&](const ft::Sample& s) { got.push_back(s); });
  EXPECT_EQ(got.size(), 2u);
  EXPECT_EQ(d.counters().missing_answers, 1u);
  EXPECT_EQ(d.outstanding(), 0u);
  const auto q = ft::example_calibration().quantisation_si();
  for (const auto& s : got) expect_within(s.wrench_si, bus.wrench, q);
  EXPECT_LT(got[0].stamp_ns, got[1].stamp_ns);
  // A request nobody answers times out after answer_timeout.
  bus.hold_answers = false;
  bus.powered = false;
  ASSERT_TRUE(d.request());
  d.service(Clock::now() + std::chrono::milliseconds(60), {});
  EXPECT_EQ(d.outstanding(), 0u);
  EXPECT_EQ(d.counters().missing_answers, 2u);
}

TEST(FtDriver, StatusErrorBitsAreReportedAndTheSampleWithheld) {
  BoardOnMemoryBus bus;
  ft::FtDriver d(bus, {});
  d.initialize();
  bus.board.set_status(ft::status_bit::kTemperature);
  ft::Sample s;
  EXPECT_EQ(d.poll(Clock::now() + std::chrono::milliseconds(1), s),
            ft::FtDriver::PollResult::status_error);
  EXPECT_EQ(d.counters().status_errors, 1u);
  EXPECT_EQ(d.counters().last_status, ft::status_bit::kTemperature | ft::status_bit::kError);
  EXPECT_EQ(d.counters().samples, 0u);
  // A saturated gauge raises its bit too.
  bus.board.set_status(0);
  bus.wrench[0] = 5000;
  EXPECT_EQ(d.poll(Clock::now() + std::chrono::milliseconds(1), s),
            ft::FtDriver::PollResult::status_error);
  EXPECT_EQ(d.counters().last_status, ft::status_bit::kGaugeSaturated | ft::status_bit::kError);
}

TEST(FtDriver, BusEventsSetTheState) {
  BoardOnMemoryBus bus;
  ft::FtDriver d(bus, {});
  d.initialize();
  EXPECT_EQ(d.counters().bus_state, can::BusState::active);
  bus.rx.push_back(can::ErrorEvent{can::ErrorKind::bus_off});
  ft::Sample s;
  d.poll(Clock::now() + std::chrono::milliseconds(1), s);
  // The error event came first, then the answers: the board is heard again, so active.
  EXPECT_EQ(d.counters().bus_errors, 1u);
  EXPECT_EQ(d.counters().last_bus_error, can::ErrorKind::bus_off);
  EXPECT_EQ(d.counters().bus_state, can::BusState::active);
  bus.down = true;
  EXPECT_EQ(d.poll(Clock::now(), s), ft::FtDriver::PollResult::send_failed);
  EXPECT_EQ(d.counters().bus_state, can::BusState::down);
}

TEST(FtBoardFiles, LoadAndRefuseWithTheLine) {
  using afford::testing::expect_throw_with;
  using afford::testing::write_temp_file;
  const auto good = write_temp_file(R"(serial: W1234
firmware: [3, 0, 12]
base_id: 33
calibrations:
  - matrix: [[1, 2, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0],
             [0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0], [-1, 0, 0, 0, 0, 1]]
    counts_per_force: 10
    counts_per_torque: 100
    force_unit: lbf
    torque_unit: lbf-in
)",
                                    ".yaml");
  const auto b = ft::BoardConfig::load(good);
  EXPECT_EQ(b.serial, "W1234");
  EXPECT_EQ(b.base_id, 33);
  EXPECT_EQ(b.calibrations.at(0).matrix(5, 0), -1);
  EXPECT_EQ(b.calibrations.at(0).torque_unit, ft::TorqueUnit::lbf_in);
  expect_throw_with<ft::ConfigError>(
      [&] {
        ft::BoardConfig::load(write_temp_file("calibrations:\n  - matrix: [[1]]\n", ".yaml"));
      },
      {":2:", "6 rows"});
  expect_throw_with<ft::ConfigError>(
      [&] { ft::BoardConfig::load(write_temp_file("serail: X\n", ".yaml")); },
      {":1:", "unknown key 'serail'"});
  expect_throw_with<ft::ConfigError>([&] { ft::BoardConfig::load("/nonexistent.yaml"); },
                                     {"cannot read board file"});
  const auto prof = ft::WrenchProfile::load(
      write_temp_file("loop: true\nkeyframes:\n  - {t: 0, wrench: [0, 0, 0, 0, 0, 0]}\n  - {t: 2, "
                      "wrench: [10, 0, -20, 0, 0, 1]}\n",
                      ".yaml"));
  EXPECT_NEAR(prof.at(1.0)[0], 5.0, 1e-12);
  EXPECT_NEAR(prof.at(3.0)[2], -10.0, 1e-12);  // looped: t = 1
  expect_throw_with<ft::ConfigError>(
      [&] {
        ft::WrenchProfile::load(
            write_temp_file("keyframes:\n  - {t: 1, wrench: [0, 0, 0, 0, 0, 0]}\n  - {t: 1, "
                            "wrench: [0, 0, 0, 0, 0, 0]}\n",
                            ".yaml"));
      },
      {":3:", "increase"});
}

}  // namespace
