// Reachability maps: generation samples/s per thread (1 vs 2 threads, same run) and query
// throughput (single poses, Eq. 5 per surface point) on a map filled by generation.
#include <benchmark/benchmark.h>

#include <random>

#include <afford/reachability/generator.hpp>
#include <afford/reachability/query.hpp>

namespace {

using namespace afford::reachability;

const afford::robot::Robot& robot() {
  static const afford::robot::Robot r =
      afford::robot::Robot::load(AFFORD_ROBOT_MODELS_DIR "/armar4_like/armar4_like.yaml");
  return r;
}

GenerationOptions options(int threads, uint64_t samples) {
  GenerationOptions o;  // the default grid: 5 cm, 2700 orientations
  o.threads = threads;
  o.samples = samples;
  return o;
}

// One iteration = 2M samples (the end-of-run count of filled cells, a scan of the map, is
// amortised) into a fresh map; items/s = samples/s.
void BM_Generate(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  const Generator gen(robot(), options(threads, 2'000'000));
  ReachabilityMap map = gen.make_map();
  for (auto _ : st) {
    map.header().samples = 0;
    gen.run(map);
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) * 2'000'000);
  st.counters["samples_per_s_per_thread"] = benchmark::Counter(
      static_cast<double>(st.iterations()) * 2'000'000 / threads, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Generate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

const ReachabilityMap& filled_map() {
  static const ReachabilityMap m = [] {
    const Generator gen(robot(), options(2, 5'000'000));
    ReachabilityMap map = gen.make_map();
    gen.run(map);
    return map;
  }();
  return m;
}

std::vector<Eigen::Isometry3d> random_poses(const Grid& g, int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nd;
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const auto& s = g.spec();
    X.translation() =
        s.min_m + (s.max_m - s.min_m).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    X.linear() =
        Eigen::Quaterniond(nd(rng), nd(rng), nd(rng), nd(rng)).normalized().toRotationMatrix();
    out.push_back(X);
  }
  return out;
}

void BM_QuerySinglePose(benchmark::State& st) {
  const auto& m = filled_map();
  const auto poses = random_poses(m.grid(), 4096);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(m.quality(poses[i++ & 4095]));
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()));
}
BENCHMARK(BM_QuerySinglePose);

// Eq. 5 at surface points of a table top 0.75 m high in front of the robot, palm down.
void BM_QueryEq5PerSurfacePoint(benchmark::State& st) {
  const auto& m = filled_map();
  const OrientationSet palm_down(m.grid(), AxisAlignment{2, Eigen::Vector3d::UnitZ()});
  std::vector<Eigen::Vector3d> pts;
  for (double x = 0.2; x < 0.8; x += 0.01) {
    for (double y = -0.5; y < 0.5; y += 0.01) pts.emplace_back(x, y, 0.75);
  }
  for (auto _ : st) benchmark::DoNotOptimize(best_qualities(m, pts, palm_down));
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * pts.size()));
  st.counters["orientations_per_point"] = static_cast<double>(palm_down.cells().size());
}
BENCHMARK(BM_QueryEq5PerSurfacePoint);

}  // namespace

BENCHMARK_MAIN();
