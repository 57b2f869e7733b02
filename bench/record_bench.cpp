// Load of `afford record` (issue 20): 640x480-class clouds (--cloud-mb, 5 MB) at --cloud-hz (30)
// and a 1 kHz wrench for --duration s (60), recorded by a real `afford record` process over the
// same DDS transport the components use. Reports, per topic, what was published, what the
// recorder's reader received and wrote (its sequence numbers, gaps = drops), the file's write
// throughput and the recorder's CPU time (wait4's rusage). A timed run, not a test:
// docs/performance.md.
//
//   record_bench [--duration 60] [--cloud-hz 30] [--cloud-mb 5] [--wrench-hz 1000]
//                [--compression zstd|none] [-o FILE]
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <afford/core/cdr.hpp>
#include <afford/core/node.hpp>
#include <afford/core/random.hpp>
#include <afford/mcap/mcap.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/msg/sensors_traits.hpp>

extern char** environ;

namespace {

namespace msg = afford::msg;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Options {
  double duration_s = 60, cloud_hz = 30, cloud_mb = 5, wrench_hz = 1000;
  std::string compression = "zstd", out;
};

// The recorder as a child process; its pid.
pid_t start_recorder(const Options& o, const std::string& file) {
  const std::string afford =
      (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "afford").string();
  std::vector<std::string> args = {afford,
                                   "record",
                                   "afford/bench/cloud",
                                   "afford/bench/wrench",
                                   "-o",
                                   file,
                                   "--compression",
                                   o.compression,
                                   "--duration",
                                   fmt::format("{}", o.duration_s + 60)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, afford.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + afford);
  return pid;
}

// Publishes both streams at their rates for the duration; returns the counts sent.
std::pair<uint64_t, uint64_t> publish(const Options& o, afford::Node& node) {
  auto clouds =
      node.publish<msg::PointCloud>("afford/bench/cloud", afford::Qos::reliable_stream(4));
  auto wrenches =
      node.publish<msg::WrenchStamped>("afford/bench/wrench", afford::Qos::reliable_stream(100));
  if (!clouds.wait_for_subscriptions(1, 60s) || !wrenches.wait_for_subscriptions(1, 60s))
    throw std::runtime_error("the recorder did not subscribe within 60 s");
  msg::PointCloud cloud;
  const auto points = static_cast<uint32_t>(o.cloud_mb * 1e6 / 15.0);  // 12 B xyz + 3 B rgb
  cloud.width(points / 480);
  cloud.height(480);
  // Depth-camera-like entropy (ranges with noise, a textured image), so compression is not
  // flattered.
  afford::SplitMix64 rng(1);
  cloud.points().resize(3 * static_cast<size_t>(cloud.width()) * 480);
  for (auto& v : cloud.points())
    v = 0.5f + 4.0f * static_cast<float>(rng.below(1u << 20)) / (1u << 20);
  cloud.colors().resize(cloud.points().size());
  for (auto& c : cloud.colors()) c = static_cast<uint8_t>(rng.below(256));
  msg::WrenchStamped w;
  uint64_t n_cloud = 0, n_wrench = 0;
  const auto start = Clock::now();
  const auto at = [&](double hz, uint64_t n) {
    return start +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(n / hz));
  };
  while (Clock::now() - start < std::chrono::duration<double>(o.duration_s)) {
    if (Clock::now() >= at(o.cloud_hz, n_cloud)) {
      cloud.header().seq(n_cloud++);
      clouds.publish(cloud);
    }
    while (Clock::now() >= at(o.wrench_hz, n_wrench)) {
      w.header().seq(n_wrench++);
      wrenches.publish(w);
    }
    std::this_thread::sleep_until(
        std::min(at(o.cloud_hz, n_cloud), at(o.wrench_hz, n_wrench)));  // pacing
  }
  clouds.flush(10s);
  wrenches.flush(10s);
  return {n_cloud, n_wrench};
}

// Per topic in the file: messages, and the publisher's header.seq values missing among them.
struct InFile {
  uint64_t messages = 0, recorder_gaps = 0;
  std::vector<uint64_t> seqs;
};

template <class T>
uint64_t header_seq(afford::CdrDecoder& d, const std::string& cdr) {
  T sample;
  d.decode(reinterpret_cast<const uint8_t*>(cdr.data()), cdr.size(), &sample);
  return sample.header().seq();
}

std::map<std::string, InFile> read_back(const std::string& file) {
  std::map<std::string, InFile> out;
  afford::CdrDecoder clouds(afford::MessageTraits<msg::PointCloud>::support());
  afford::CdrDecoder wrenches(afford::MessageTraits<msg::WrenchStamped>::support());
  std::map<std::string, uint32_t> next;
  afford::mcap::Reader(file).read_messages([&](const auto& c, const auto*, const auto& m) {
    InFile& f = out[c.topic];
    ++f.messages;
    f.recorder_gaps += m.sequence - next[c.topic];
    next[c.topic] = m.sequence + 1;
    f.seqs.push_back(c.topic == "afford/bench/cloud"
                         ? header_seq<msg::PointCloud>(clouds, m.data)
                         : header_seq<msg::WrenchStamped>(wrenches, m.data));
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"afford record under load: clouds and a 1 kHz wrench"};
  app.add_option("--duration", o.duration_s)->capture_default_str();
  app.add_option("--cloud-hz", o.cloud_hz)->capture_default_str();
  app.add_option("--cloud-mb", o.cloud_mb)->capture_default_str();
  app.add_option("--wrench-hz", o.wrench_hz)->capture_default_str();
  app.add_option("--compression", o.compression)
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  app.add_option("-o", o.out, "keep the recording here (default: a temporary file, removed)");
  CLI11_PARSE(app, argc, argv);
  if (std::getenv("AFFORD_DOMAIN") == nullptr) setenv("AFFORD_DOMAIN", "92", 1);
  const std::string file =
      o.out.empty() ? (std::filesystem::temp_directory_path() / "record_bench.mcap").string()
                    : o.out;
  const pid_t rec = start_recorder(o, file);
  afford::Node node;
  const auto [n_cloud, n_wrench] = publish(o, node);
  kill(rec, SIGINT);
  int status = 0;
  rusage usage{};
  wait4(rec, &status, 0, &usage);
  const double cpu_s = usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
                       1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  const auto back = read_back(file);
  const double mb = std::filesystem::file_size(file) / 1e6;
  fmt::print(
      "| topic | published | in the file | recorder's drops (sequence gaps) | publisher's seq "
      "missing |\n| --- | --- | --- | --- | --- |\n");
  for (const auto& [topic, published] :
       {std::pair{"afford/bench/cloud", n_cloud}, std::pair{"afford/bench/wrench", n_wrench}}) {
    const InFile& f = back.count(topic) ? back.at(topic) : InFile{};
    fmt::print("| {} | {} | {} | {} | {} |\n", topic, published, f.messages, f.recorder_gaps,
               published - f.seqs.size());
  }
  const double input_mb = n_cloud * o.cloud_mb + n_wrench * 1e-4;
  fmt::print(
      "\nrecorder exit {}; {:.0f} MB in over {:.0f} s ({:.1f} MB/s), file {:.0f} MB ({}), recorder "
      "CPU {:.1f} s = {:.0f} % of one core, peak memory {:.0f} MB\n",
      WIFEXITED(status) ? WEXITSTATUS(status) : -1, input_mb, o.duration_s, input_mb / o.duration_s,
      mb, o.compression, cpu_s, 100 * cpu_s / o.duration_s, usage.ru_maxrss / 1024.0);
  if (o.out.empty()) std::filesystem::remove(file);
  return 0;
}
