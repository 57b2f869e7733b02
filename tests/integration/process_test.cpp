// Separate processes: the example components, the `afford` CLI and the runtime in this process.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>

#include <nlohmann/json.hpp>

#include <afford/core/component.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/monitor.hpp>
#include <afford/core/service.hpp>
#include <afford/msg/examples_traits.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;
using afford::testing::run;
using Liveness = afford::ComponentMonitor::Liveness;

afford::Node::Options opts(const std::string& name) {
  afford::Node::Options o;
  o.name = name;
  return o;
}

const afford::ComponentMonitor::Entry* find(const std::vector<afford::ComponentMonitor::Entry>& es,
                                            const std::string& name) {
  for (const auto& e : es) {
    if (e.status.name() == name) return &e;
  }
  return nullptr;
}

TEST(Processes, TypedSamplesFromAnotherProcess) {
  afford::Node node(opts("test"));
  std::mutex m;
  std::condition_variable cv;
  std::vector<afford::msg::PoseStamped> got;
  auto sub =
      node.subscribe<afford::msg::PoseStamped>("test/pose", [&](const afford::msg::PoseStamped& p) {
        std::lock_guard l(m);
        got.push_back(p);
        cv.notify_all();
      });
  Child talker({bin("afford-example-talker"), "--name", "talker1", "--set", "topic=test/pose",
                "--set", "rate_hz=100", "--set", "height_m=1.5"});
  std::unique_lock l(m);
  ASSERT_TRUE(cv.wait_for(l, 15s, [&] { return got.size() >= 10; })) << talker.stderr_text();
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header().frame_id(), "world");
    EXPECT_DOUBLE_EQ(got[i].pose().position().z(), 1.5);
    if (i > 0) {
      EXPECT_GT(got[i].header().seq(), got[i - 1].header().seq());
    }
  }
  l.unlock();
  EXPECT_EQ(talker.stop(), afford::kExitOk);
}

TEST(Processes, ServiceOfAnotherProcess) {
  Child listener({bin("afford-example-listener"), "--name", "listener1", "--set",
                  "topic=test/pose2", "--set", "service=test/stats"});
  Child talker({bin("afford-example-talker"), "--name", "talker2", "--set", "topic=test/pose2",
                "--set", "rate_hz=200"});
  afford::Node node(opts("test"));
  afford::ServiceClient<afford::examples::StatsRequest, afford::examples::StatsReply> client(
      node, "test/stats");
  ASSERT_TRUE(client.wait_for_server(15s)) << listener.stderr_text();
  afford::examples::StatsRequest req;
  req.note("ping");
  uint64_t received = 0;
  ASSERT_TRUE(afford::testing::eventually(
      [&] {
        auto r = client.call(req, 5s);
        EXPECT_TRUE(r.ok()) << r.error;
        EXPECT_EQ(r.reply.note(), "ping");
        received = r.reply.received();
        return received >= 20;
      },
      15s));
  EXPECT_EQ(talker.stop(), afford::kExitOk);
  EXPECT_EQ(listener.stop(), afford::kExitOk);
}

TEST(Processes, KilledProcessIsReportedDeadStoppedOneStopped) {
  afford::Node node(opts("monitor"));
  afford::ComponentMonitor monitor(node);
  Child victim({bin("afford-example-talker"), "--name", "victim", "--set", "topic=test/p3"});
  Child polite({bin("afford-example-talker"), "--name", "polite", "--set", "topic=test/p3"});
  ASSERT_TRUE(monitor.wait_until(
      [&](const auto& es) {
        const auto* v = find(es, "victim");
        const auto* p = find(es, "polite");
        return v && p && v->status.state() == afford::msg::COMPONENT_ACTIVE &&
               p->status.state() == afford::msg::COMPONENT_ACTIVE;
      },
      15s));
  EXPECT_EQ(find(monitor.snapshot(), "victim")->status.pid(), victim.pid());

  const auto t_kill = std::chrono::steady_clock::now();
  victim.signal(SIGKILL);
  ASSERT_TRUE(monitor.wait_until(
      [&](const auto& es) { return find(es, "victim")->liveness == Liveness::dead; }, 10s));
  const double detect_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_kill).count();
  // Lease 1 s (kHeartbeatLeaseS) plus discovery's check period; far below the 20 s participant
  // lease.
  EXPECT_LT(detect_s, 3.0);
  std::printf("killed process reported dead after %.2f s\n", detect_s);

  EXPECT_EQ(polite.stop(), afford::kExitOk);
  ASSERT_TRUE(monitor.wait_until(
      [&](const auto& es) { return find(es, "polite")->liveness == Liveness::stopped; }, 10s));
  EXPECT_EQ(find(monitor.snapshot(), "polite")->status.state(), afford::msg::COMPONENT_FINISHED);
  EXPECT_EQ(find(monitor.snapshot(), "victim")->liveness, Liveness::dead);
}

TEST(Processes, LogRecordsArriveOnTheLogTopic) {
  afford::Node node(opts("test"));
  std::mutex m;
  std::condition_variable cv;
  std::vector<afford::msg::LogRecord> logs;
  auto sub = node.subscribe<afford::msg::LogRecord>(
      afford::kLogTopic,
      [&](const afford::msg::LogRecord& r) {
        std::lock_guard l(m);
        logs.push_back(r);
        cv.notify_all();
      },
      afford::Qos::state(afford::kLogHistory));
  Child talker({bin("afford-example-talker"), "--name", "logger", "--set", "topic=test/log"});
  const auto has = [&](const std::string& text) {
    for (const auto& r : logs) {
      if (r.message().find(text) != std::string::npos) return true;
    }
    return false;
  };
  std::unique_lock l(m);
  // Records logged before we were discovered come from the writer's history (transient local);
  // their arrival also proves the writer has matched us, so what follows is delivered live.
  ASSERT_TRUE(cv.wait_for(l, 15s, [&] { return has("active on DDS domain"); }))
      << talker.stderr_text();
  talker.signal(
      SIGTERM);  // the talker logs that it got the signal while its log writer still exists
  ASSERT_TRUE(cv.wait_for(l, 10s, [&] { return has("received SIGTERM"); }));
  for (const auto& r : logs) {
    if (r.message().find("received SIGTERM") == std::string::npos) continue;
    EXPECT_EQ(r.component_name(), "logger");
    EXPECT_EQ(r.level(), afford::msg::LOG_INFO);
    EXPECT_EQ(r.pid(), talker.pid());
  }
  l.unlock();
  EXPECT_EQ(talker.wait(10s), afford::kExitOk);
}

TEST(Processes, BadParametersGiveClearErrorsAndExitCodes) {
  auto r = run({bin("afford-example-talker"), "--set", "rate_hz=fast"}, 20s);
  EXPECT_EQ(r.exit_code, afford::kExitConfig);
  EXPECT_NE(r.err.find("parameter 'rate_hz' (--set): expected double, got 'fast'"),
            std::string::npos)
      << r.err;

  r = run({bin("afford-example-talker"), "--set", "rate_hz=-5"}, 20s);
  EXPECT_EQ(r.exit_code, afford::kExitConfig);
  EXPECT_NE(r.err.find("below the minimum"), std::string::npos) << r.err;

  const std::string file = "/tmp/afford-process-test-params.yaml";
  std::ofstream(file) << "rate_hz: 5\nradius: 2\n";
  r = run({bin("afford-example-talker"), "--params", file}, 20s);
  EXPECT_EQ(r.exit_code, afford::kExitConfig);
  EXPECT_NE(r.err.find("unknown parameter 'radius' (" + file + ":2)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("radius_m"), std::string::npos) << r.err;  // says what exists
  std::remove(file.c_str());

  r = run({bin("afford-example-talker"), "--domain", "999"}, 20s);
  EXPECT_EQ(r.exit_code, afford::kExitUsage);
  r = run({bin("afford-example-talker"), "--nonsense"}, 20s);
  EXPECT_EQ(r.exit_code, afford::kExitUsage);
  r = run({bin("afford-example-talker")}, 20s, {{"AFFORD_TRANSPORT", "carrier-pigeon"}});
  EXPECT_EQ(r.exit_code, afford::kExitConfig);
  EXPECT_NE(r.err.find("AFFORD_TRANSPORT"), std::string::npos) << r.err;
}

TEST(Processes, CliEchoListHzAndComponents) {
  Child talker({bin("afford-example-talker"), "--name", "echoed", "--set", "topic=test/echo",
                "--set", "height_m=1.25", "--set", "rate_hz=50"});
  auto r =
      run({bin("afford"), "topic", "echo", "test/echo", "-n", "2", "--json", "--wait", "15"}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["header"]["frame_id"], "world");
    EXPECT_DOUBLE_EQ(j["pose"]["position"]["z"].get<double>(), 1.25);
    ++n;
  }
  EXPECT_EQ(n, 2);

  r = run({bin("afford"), "topic", "echo", "test/echo", "-n", "1", "--wait", "15"}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  frame_id: world\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    z: 1.25\n"), std::string::npos) << r.out;

  // State QoS: the last parameters arrive at once although they were published long before.
  r = run({bin("afford"), "topic", "echo", "afford/system/parameters", "-n", "1", "--json",
           "--wait", "15"},
          30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["component_name"], "echoed");

  r = run({bin("afford"), "topic", "list", "-v", "--wait", "3"}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("test/echo  [afford::msg::PoseStamped]  1 publisher(s)"), std::string::npos)
      << r.out;

  r = run({bin("afford"), "component", "list", "--json", "--wait", "3"}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"name\":\"echoed\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"liveness\":\"alive\""), std::string::npos) << r.out;

  r = run({bin("afford"), "topic", "hz", "test/echo", "--duration", "2", "--wait", "15"}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("average rate: "), std::string::npos) << r.out;

  r = run({bin("afford"), "topic", "echo", "test/nothing-here", "--wait", "0.5"}, 30s);
  EXPECT_EQ(r.exit_code, afford::kExitUnavailable);
  EXPECT_NE(r.err.find("no publisher of topic 'test/nothing-here'"), std::string::npos) << r.err;
  EXPECT_EQ(talker.stop(), afford::kExitOk);
}

}  // namespace
