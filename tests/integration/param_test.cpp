// Issue 24: `afford param get|set` on a live component. The camera's rate is a runtime parameter:
// a change is checked as at start, shows in `param get` and `component describe`, and the clouds
// come at the new rate; values out of range, parameters fixed at start and unknown names are
// refused with the reason and change nothing.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>

#include <afford/core/node.hpp>
#include <afford/msg/sensors_traits.hpp>
#include <afford/msg/time.hpp>

#include "test_support.hpp"

namespace {

using afford::testing::bin;
using afford::testing::Child;
using afford::testing::run;
using namespace std::chrono_literals;

const std::string kScenes = AFFORD_SCENES_DIR;
constexpr const char* kCamera = "param-camera";
constexpr const char* kCloudTopic = "test/param/points";

// The stamps (ns) of the clouds received, in order.
struct Stamps {
  std::mutex m;
  std::condition_variable cv;
  std::vector<int64_t> ns;
  // Waits for n more stamps than `after`; returns whether they came.
  bool wait_for_more(size_t after, size_t n, std::chrono::seconds timeout) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, timeout, [&] { return ns.size() >= after + n; });
  }
  size_t size() {
    std::lock_guard lock(m);
    return ns.size();
  }
  // The shortest interval between consecutive stamps from index `from` on (s).
  double shortest_interval_s(size_t from) {
    std::lock_guard lock(m);
    double best = 1e9;
    for (size_t i = std::max<size_t>(from, 1); i < ns.size(); ++i)
      best = std::min(best, 1e-9 * static_cast<double>(ns[i] - ns[i - 1]));
    return best;
  }
};

afford::testing::RunResult param(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {bin("afford"), "param"};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, 60s);
}

TEST(Param, ARuntimeParameterChangesWhileTheComponentRuns) {
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  Stamps stamps;
  auto sub = node.subscribe<afford::msg::PointCloud>(
      kCloudTopic,
      [&](const afford::msg::PointCloud& c) {
        std::lock_guard lock(stamps.m);
        stamps.ns.push_back(afford::msg::to_ns(c.header().stamp()));
        stamps.cv.notify_all();
      },
      afford::Qos::sensor(10));
  // A small image renders in milliseconds, so the rate is the camera's schedule, not its work.
  Child camera({bin("afford-sim-camera"), "--name", kCamera, "--set",
                "scene=" + kScenes + "/staircase.yaml", "--set", "camera=front_2m", "--set",
                "width=64", "--set", "height=48", "--set", "imu_rate_hz=0", "--set", "rate_hz=1",
                "--set", std::string("cloud_topic=") + kCloudTopic});
  ASSERT_TRUE(stamps.wait_for_more(0, 3, 60s)) << camera.stderr_text();
  EXPECT_GE(stamps.shortest_interval_s(0), 0.9) << "1 Hz at start";

  const auto got = param({"get", kCamera, "rate_hz"});
  ASSERT_EQ(got.exit_code, 0) << got.err;
  EXPECT_EQ(got.out, "1\n");
  const auto set = param({"set", kCamera, "rate_hz", "20"});
  ASSERT_EQ(set.exit_code, 0) << set.err << camera.stderr_text();
  EXPECT_EQ(set.out, std::string(kCamera) + ": rate_hz = 20 (was 1)\n");
  // After the 1 s wait under way at the change, the clouds come every 50 ms.
  const size_t at_change = stamps.size();
  ASSERT_TRUE(stamps.wait_for_more(at_change, 8, 60s)) << camera.stderr_text();
  EXPECT_LT(stamps.shortest_interval_s(at_change + 2), 0.5) << "the new rate";
  EXPECT_EQ(param({"get", kCamera, "rate_hz"}).out, "20\n");
  EXPECT_NE(camera.stderr_text().find("parameter rate_hz set at run time: 20 (was 1)"),
            std::string::npos)
      << camera.stderr_text();

  const auto high = param({"set", kCamera, "rate_hz", "5000"});
  EXPECT_EQ(high.exit_code, 64);
  EXPECT_NE(high.err.find("above the maximum 1000"), std::string::npos) << high.err;
  const auto fixed = param({"set", kCamera, "width", "640"});
  EXPECT_EQ(fixed.exit_code, 64);
  EXPECT_NE(fixed.err.find("'width' is fixed at start"), std::string::npos) << fixed.err;
  EXPECT_NE(fixed.err.find("rate_hz"), std::string::npos) << "names what can change: " << fixed.err;
  const auto unknown = param({"set", kCamera, "rate", "2"});
  EXPECT_EQ(unknown.exit_code, 64);
  EXPECT_NE(unknown.err.find("no parameter 'rate'"), std::string::npos) << unknown.err;
  const auto typo = param({"get", kCamera, "rate_hzz"});
  EXPECT_EQ(typo.exit_code, 64);
  EXPECT_NE(typo.err.find("did you mean 'rate_hz'"), std::string::npos) << typo.err;
  EXPECT_EQ(param({"get", kCamera, "rate_hz"}).out, "20\n") << "refused changes change nothing";

  // Every component's log level is a runtime parameter.
  const auto level = param({"set", kCamera, "log_level", "debug"});
  EXPECT_EQ(level.exit_code, 0) << level.err;
  EXPECT_NE(level.out.find("log_level = debug (was info)"), std::string::npos) << level.out;

  // describe shows the default, the range and what can change.
  const auto d = run({bin("afford"), "component", "describe", kCamera, "--json"}, 60s);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  bool seen = false;
  const auto described = nlohmann::json::parse(d.out);
  for (const auto& p : described["parameters"]) {
    if (p["name"] != "rate_hz") continue;
    seen = true;
    EXPECT_EQ(p["value"], "20");
    EXPECT_EQ(p["default"], "10");
    EXPECT_EQ(p["range"], "[0.01, 1000]");
    EXPECT_TRUE(p["runtime"].get<bool>());
  }
  EXPECT_TRUE(seen) << d.out;

  const auto absent =
      run({bin("afford"), "param", "set", "no-such-camera", "rate_hz", "2", "--timeout", "2"}, 60s);
  EXPECT_EQ(absent.exit_code, 69);
  EXPECT_NE(absent.err.find("no component 'no-such-camera'"), std::string::npos) << absent.err;
}

}  // namespace
