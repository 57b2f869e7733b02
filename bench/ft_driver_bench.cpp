// The force-torque driver's own cost per sample on this machine (no CAN here): a poll through the
// driver logic against the board simulator on an in-memory bus (request encode, board answer,
// two frames decoded and paired, calibration, bias, filter), and the protocol pieces alone.
// The bus itself is measured in the vcan VM by bench/ft_bench.sh.
#include <benchmark/benchmark.h>

#include <afford/hal/ft/board_sim.hpp>
#include <afford/hal/ft/driver.hpp>

#include "../tests/hal/memory_bus.hpp"

namespace {

namespace ft = afford::hal::ft;

void BM_DriverPollOnMemoryBus(benchmark::State& state) {
  ft::testing::BoardOnMemoryBus bus;
  bus.wrench << 12.5, -3.25, -40.0, 0.75, -0.2, 0.05;
  ft::FtDriver d(bus, {});
  d.initialize();
  d.set_low_pass(100, 1000);
  int n = 0;
  const ft::FtDriver::SampleCallback count = [&](const ft::Sample&) { ++n; };
  for (auto _ : state) {
    d.request();
    d.service(std::chrono::steady_clock::time_point{}, count);  // handle what is there, no wait
  }
  if (n != state.iterations()) state.SkipWithError("a poll did not complete");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DriverPollOnMemoryBus);

void BM_DecodeAnswerPairAndWrench(benchmark::State& state) {
  const auto cal = ft::example_calibration();
  const auto even = ft::encode(0x20, ft::GaugesEven{0, {1200, -300, 4500}});
  const auto odd = ft::encode(0x20, ft::GaugesOdd{{-800, 2100, 60}});
  for (auto _ : state) {
    const auto a = ft::decode_answer(0x20, even);
    const auto b = ft::decode_answer(0x20, odd);
    const auto& e = std::get<ft::GaugesEven>(a);
    const auto& o = std::get<ft::GaugesOdd>(b);
    benchmark::DoNotOptimize(cal.wrench_si({e.sg[0], o.sg[0], e.sg[1], o.sg[1], e.sg[2], o.sg[2]}));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DecodeAnswerPairAndWrench);

void BM_BoardAnswer(benchmark::State& state) {
  ft::BoardSim board({});
  ft::Vector6 w;
  w << 12.5, -3.25, -40.0, 0.75, -0.2, 0.05;
  const auto req = ft::request_gauges(0x20);
  for (auto _ : state) benchmark::DoNotOptimize(board.answer(req, w));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BoardAnswer);

}  // namespace

BENCHMARK_MAIN();
