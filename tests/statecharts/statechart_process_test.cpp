// afford-statechart as a process over DDS: events from the events topic and from a wrench topic
// drive the chart; its transitions and configuration come back on their topics (what
// `afford topic echo afford/statechart/transitions` shows). Bad charts and data are refused at
// start.
#include <condition_variable>
#include <fstream>
#include <mutex>

#include <gtest/gtest.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/msg/statechart_traits.hpp>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using afford::testing::bin;
using afford::testing::Child;

const char* kChart = R"SCXML(<scxml initial="idle" datamodel="afford" name="push">
  <datamodel><data id="f_min" expr="100"/></datamodel>
  <state id="idle"><transition event="go" target="pushing"/></state>
  <state id="pushing">
    <onentry><send event="timeout" delay="10s" id="t"/></onentry>
    <onexit><cancel sendid="t"/></onexit>
    <transition event="wrench" cond="_event.data.force >= f_min" target="verified"/>
    <transition event="stop" target="idle"/>
  </state>
  <final id="verified"/>
</scxml>)SCXML";

struct Log {
  std::mutex m;
  std::condition_variable cv;
  std::vector<afford::msg::StatechartTransition> transitions;
  std::vector<afford::msg::StatechartState> states;
  bool wait(const std::function<bool()>& pred, std::chrono::milliseconds t) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, t, pred);
  }
};

TEST(StatechartProcess, EventsInTransitionsOut) {
  const auto file = afford::testing::write_temp_file(kChart, ".scxml");
  afford::Node node(afford::Node::Options{"test", std::nullopt, std::nullopt});
  Log log;
  auto tsub = node.subscribe<afford::msg::StatechartTransition>(
      "afford/statechart/transitions",
      [&](const afford::msg::StatechartTransition& t) {
        std::lock_guard lock(log.m);
        log.transitions.push_back(t);
        log.cv.notify_all();
      },
      afford::Qos::events());
  auto ssub = node.subscribe<afford::msg::StatechartState>(
      "afford/statechart/state",
      [&](const afford::msg::StatechartState& s) {
        std::lock_guard lock(log.m);
        log.states.push_back(s);
        log.cv.notify_all();
      },
      afford::Qos::state());
  auto events =
      node.publish<afford::msg::StatechartEvent>("afford/statechart/events", afford::Qos::events());
  auto wrench = node.publish<afford::msg::WrenchStamped>("test/wrench", afford::Qos::sensor());
  Child chart({bin("afford-statechart"), "--name", "push1", "--set", "chart=" + file, "--set",
               "wrench_topic=test/wrench", "--set", "data=[f_min=20]"});
  ASSERT_TRUE(log.wait([&] { return !log.states.empty(); }, 30s)) << chart.stderr_text();
  ASSERT_TRUE(node.wait_for_endpoints(
      [](const auto& eps) {
        int readers = 0;
        for (const auto& e : eps)
          readers +=
              !e.is_writer && (e.topic == "afford/statechart/events" || e.topic == "test/wrench");
        return readers == 2;
      },
      30s));
  {
    std::lock_guard lock(log.m);
    EXPECT_EQ(log.states.front().active(), std::vector<std::string>{"idle"});
    EXPECT_EQ(log.states.back().statechart(), "push1");
  }
  auto send = [&](const std::string& name, const std::string& to = "") {
    afford::msg::StatechartEvent e;
    e.name(name);
    e.statechart(to);
    events.publish(e);
  };
  send("go", "someone_else");  // not for this chart
  // `afford statechart send --to` a chart that does not run is an error naming the ones that do;
  // one that runs gets it, and the tool says so.
  auto r = afford::testing::run(
      {bin("afford"), "statechart", "send", "noop", "--to", "nosuch", "--wait", "3"}, 30s);
  EXPECT_EQ(r.exit_code, 69) << r.out << r.err;
  EXPECT_NE(r.err.find("no statechart 'nosuch' on the domain within 3 s (running: push1)"),
            std::string::npos)
      << r.err;
  r = afford::testing::run({bin("afford"), "statechart", "send", "noop", "--to", "push1"}, 30s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("sent 'noop' to statechart 'push1' (1 listening)"), std::string::npos)
      << r.out;
  send("go");
  ASSERT_TRUE(log.wait(
      [&] { return !log.transitions.empty() && log.transitions.back().target() == "pushing"; },
      10s))
      << chart.stderr_text();
  // 15 N is below f_min = 20 (the --set data beat the chart's 100); 25 N verifies.
  afford::msg::WrenchStamped w;
  w.wrench().force().z(-15.0);
  wrench.publish(w);
  w.wrench().force().z(-25.0);
  // Sensor QoS is best effort: publish until the chart has seen one.
  ASSERT_TRUE(afford::testing::eventually(
      [&] {
        wrench.publish(w);
        std::lock_guard lock(log.m);
        return log.transitions.back().target() == "verified";
      },
      10s));
  std::lock_guard lock(log.m);
  const auto& t = log.transitions.back();
  EXPECT_EQ(t.source(), "pushing");
  EXPECT_EQ(t.event(), "wrench");
  EXPECT_EQ(t.active(), std::vector<std::string>{"verified"});
  // The initial entry counts as a transition (the transitions topic is volatile: a reader that
  // matched late misses it; the state topic keeps it for late joiners).
  EXPECT_EQ(log.states.front().transitions(), 1u);
  EXPECT_EQ(chart.wait(10s), 0) << "a top-level final ends the component";
}

TEST(StatechartProcess, BadChartOrDataIsAConfigurationError) {
  const auto bad = afford::testing::write_temp_file(
      "<scxml><state id=\"a\">\n<transition target=\"b\"/></state></scxml>", ".scxml");
  auto r = afford::testing::run({bin("afford-statechart"), "--set", "chart=" + bad}, 30s);
  EXPECT_EQ(r.exit_code, afford::kExitConfig);
  EXPECT_NE(r.err.find(":2: transition target 'b'"), std::string::npos) << r.err;
  const auto good = afford::testing::write_temp_file(kChart, ".scxml");
  r = afford::testing::run(
      {bin("afford-statechart"), "--set", "chart=" + good, "--set", "data=[nope=1]"}, 30s);
  EXPECT_EQ(r.exit_code, afford::kExitConfig);
  EXPECT_NE(r.err.find("no <data id=\"nope\">"), std::string::npos) << r.err;
}

}  // namespace
