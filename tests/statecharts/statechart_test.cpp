// The SCXML engine: expressions, parsing (and its errors with lines), and the run-time semantics
// the verification statechart relies on: hierarchy (entry/exit order), guards on event data,
// timeouts by delayed sends and their cancellation, done.state events and final states, eventless
// transitions, external sends to the host, error.execution.
#include <gtest/gtest.h>

#include <afford/statechart/statechart.hpp>

#include "test_support.hpp"

namespace {

namespace sc = afford::statechart;
using namespace std::chrono_literals;
using T = sc::Session::Clock::time_point;

sc::Value eval(const std::string& text, const std::map<std::string, sc::Value>& vars = {}) {
  sc::Scope s;
  s.lookup = [&](const std::string& n) -> const sc::Value* {
    const auto it = vars.find(n);
    return it == vars.end() ? nullptr : &it->second;
  };
  s.in_state = [](const std::string& id) { return id == "pushing"; };
  return sc::Expression::parse(text).evaluate(s);
}

TEST(StatechartExpression, PrecedenceTypesAndErrors) {
  EXPECT_EQ(eval("1 + 2 * 3"), sc::Value(7.0));
  EXPECT_EQ(eval("(1 + 2) * 3"), sc::Value(9.0));
  EXPECT_EQ(eval("-2 * -3"), sc::Value(6.0));
  EXPECT_EQ(eval("force >= 20 && d <= 0.01", {{"force", 25.0}, {"d", 0.005}}), sc::Value(true));
  EXPECT_EQ(eval("!(force > 20) || false", {{"force", 25.0}}), sc::Value(false));
  EXPECT_EQ(eval("'h' + 3"), sc::Value(std::string("h3")));
  EXPECT_EQ(eval("name == 'lean'", {{"name", std::string("lean")}}), sc::Value(true));
  EXPECT_EQ(eval("In('pushing') && !In('idle')"), sc::Value(true));
  EXPECT_EQ(eval("_event.data.force / 2", {{"_event.data.force", 30.0}}), sc::Value(15.0));
  using afford::testing::expect_throw_with;
  expect_throw_with<sc::ExpressionError>([] { eval("1 +"); }, {"'1 +'", "ends early"});
  expect_throw_with<sc::ExpressionError>([] { eval("(1"); }, {"')' expected"});
  expect_throw_with<sc::ExpressionError>([] { eval("missing > 1"); },
                                         {"unknown variable 'missing'"});
  expect_throw_with<sc::ExpressionError>([] { eval("'a' * 2"); }, {"needs numbers"});
  expect_throw_with<sc::ExpressionError>([] { eval("1 / 0"); }, {"division by zero"});
  EXPECT_TRUE(sc::event_matches("error", "error.execution"));
  EXPECT_TRUE(sc::event_matches("wrench stop", "stop"));
  EXPECT_TRUE(sc::event_matches("done.state.*", "done.state.verify"));
  EXPECT_TRUE(sc::event_matches("*", "anything"));
  EXPECT_FALSE(sc::event_matches("err", "error.execution"));
  EXPECT_FALSE(sc::event_matches("wrench", "wrenches"));
}

// A miniature of the verification statechart.
const char* kPush = R"SCXML(<?xml version="1.0"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="idle" datamodel="afford" name="push">
  <datamodel>
    <data id="pushes" expr="0"/>
    <data id="peak" expr="0"/>
    <data id="f_min" expr="20"/>
  </datamodel>
  <state id="idle">
    <onentry><log label="enter" expr="'idle'"/></onentry>
    <onexit><log label="exit" expr="'idle'"/></onexit>
    <transition event="go" target="pushing"/>
  </state>
  <state id="verify" initial="approach">
    <onentry><log label="enter" expr="'verify'"/></onentry>
    <onexit><log label="exit" expr="'verify'"/></onexit>
    <transition event="stop" target="retract"/>
    <transition event="done.state.verify" cond="In('verified')" target="done"/>
    <transition event="done.state.verify" target="idle"/>
    <state id="approach">
      <transition event="contact" target="pushing"/>
    </state>
    <state id="pushing">
      <onentry>
        <log label="enter" expr="'pushing'"/>
        <assign location="pushes" expr="pushes + 1"/>
        <send event="timeout" delay="2s" id="push_timer"/>
      </onentry>
      <onexit><log label="exit" expr="'pushing'"/><cancel sendid="push_timer"/></onexit>
      <transition event="wrench" cond="_event.data.force > peak">
        <assign location="peak" expr="_event.data.force"/>
      </transition>
      <transition event="wrench" cond="peak >= f_min" target="verified"/>
      <transition event="timeout" target="rejected"/>
    </state>
    <final id="verified"/>
    <final id="rejected"/>
  </state>
  <state id="retract">
    <onentry><send event="move" target="afford:robot" type="afford"><param name="to" expr="'pre_contact'"/></send></onentry>
    <transition target="idle"/>
  </state>
  <final id="done"/>
</scxml>
)SCXML";

struct Recorder {
  std::vector<std::string> log, transitions, sends;
  sc::Session::Hooks hooks(bool accept_sends = true) {
    sc::Session::Hooks h;
    h.log = [this](const std::string& label, const std::string& text) {
      log.push_back(label + " " + text);
    };
    h.transition = [this](const std::string& a, const std::string& b, const std::string& e) {
      transitions.push_back(a + ">" + b + (e.empty() ? "" : " on " + e));
    };
    h.send = [this, accept_sends](const sc::Send& s) {
      sends.push_back(s.target + " " + s.event + " to=" + sc::to_string(s.params.at("to")));
      return accept_sends;
    };
    return h;
  }
};

sc::Event wrench(double force) {
  return {"wrench", {{"force", force}}};
}

TEST(StatechartSession, HierarchyGuardsAndFinalStates) {
  const auto chart = sc::Statechart::parse(kPush, "push.scxml");
  Recorder r;
  sc::Session s(chart, r.hooks());
  const T t0{};
  s.start(t0);
  EXPECT_EQ(s.active(), std::vector<std::string>{"idle"});
  s.submit({"go", {}}, t0);
  EXPECT_EQ(s.active(), (std::vector<std::string>{"verify", "pushing"}));
  EXPECT_EQ(r.log,
            (std::vector<std::string>{"enter idle", "exit idle", "enter verify", "enter pushing"}));
  EXPECT_EQ(*s.data("pushes"), sc::Value(1.0));
  ASSERT_TRUE(s.next_timer());
  EXPECT_EQ(*s.next_timer(), t0 + 2s);
  // Wrench samples: the peak is tracked by a targetless transition; 20 N verifies.
  s.submit(wrench(12), t0 + 100ms);
  EXPECT_TRUE(s.in("pushing"));
  EXPECT_EQ(*s.data("peak"), sc::Value(12.0));
  s.submit(wrench(25), t0 + 200ms);  // first transition in document order: the peak
  EXPECT_TRUE(s.in("pushing"));
  s.submit(wrench(21), t0 + 300ms);  // peak 25 >= 20
  EXPECT_FALSE(s.running()) << "verified -> done.state.verify -> the top-level final 'done'";
  EXPECT_FALSE(s.next_timer()) << "leaving 'pushing' cancelled its timeout";
  EXPECT_EQ(r.log.back(), "exit verify");
  EXPECT_EQ(r.transitions.back(), "verify>done on done.state.verify");
}

TEST(StatechartSession, TimeoutByDelayedSend) {
  const auto chart = sc::Statechart::parse(kPush, "push.scxml");
  Recorder r;
  sc::Session s(chart, r.hooks());
  const T t0{};
  s.start(t0);
  s.submit({"go", {}}, t0);
  s.advance(t0 + 1999ms);
  EXPECT_TRUE(s.in("pushing"));
  s.advance(t0 + 2s);
  // rejected -> done.state.verify without In('verified') -> back to idle; a second push.
  EXPECT_EQ(s.active(), std::vector<std::string>{"idle"});
  EXPECT_TRUE(s.running());
  s.submit({"go", {}}, t0 + 3s);
  EXPECT_EQ(*s.data("pushes"), sc::Value(2.0));
  EXPECT_EQ(*s.next_timer(), t0 + 5s);
}

TEST(StatechartSession, StopFromANestedStateAndExternalSends) {
  const auto chart = sc::Statechart::parse(kPush, "push.scxml");
  Recorder r;
  sc::Session s(chart, r.hooks());
  const T t0{};
  s.start(t0);
  s.submit({"go", {}}, t0);
  r.log.clear();
  s.submit({"stop", {}}, t0 + 1s);
  // Exit innermost first, the send to the host, then the eventless transition back to idle.
  EXPECT_EQ(r.log, (std::vector<std::string>{"exit pushing", "exit verify", "enter idle"}));
  EXPECT_EQ(r.sends, std::vector<std::string>{"afford:robot move to=pre_contact"});
  EXPECT_EQ(s.active(), std::vector<std::string>{"idle"});
  EXPECT_FALSE(s.next_timer());
  // A host that refuses a send gets error.communication (here unhandled: ignored).
  Recorder r2;
  sc::Session s2(chart, r2.hooks(false));
  s2.start(t0);
  s2.submit({"go", {}}, t0);
  s2.submit({"stop", {}}, t0);
  EXPECT_EQ(s2.active(), std::vector<std::string>{"idle"});
}

TEST(StatechartSession, ErrorsInExpressionsRaiseErrorExecution) {
  const auto chart = sc::Statechart::parse(R"SCXML(<scxml initial="a" datamodel="afford">
  <datamodel><data id="n" expr="0"/></datamodel>
  <state id="a">
    <transition event="check" cond="undefined_thing > 1" target="b"/>
    <transition event="error.execution" target="failed">
      <assign location="n" expr="n + 1"/>
    </transition>
  </state>
  <state id="b"/>
  <state id="failed">
    <onentry>
      <if cond="n == 1"><log label="branch" expr="'first'"/>
      <elseif cond="n == 2"/><log label="branch" expr="'second'"/>
      <else/><log label="branch" expr="'other'"/></if>
    </onentry>
  </state>
</scxml>)SCXML",
                                           "inline");
  Recorder r;
  sc::Session s(chart, r.hooks());
  s.start(T{});
  s.submit({"check", {}}, T{});
  EXPECT_EQ(s.active(), std::vector<std::string>{"failed"});
  EXPECT_EQ(*s.data("n"), sc::Value(1.0));
  EXPECT_EQ(r.log, std::vector<std::string>{"branch first"});
}

TEST(StatechartParse, FaultsNameTheLine) {
  using afford::testing::expect_throw_with;
  auto bad = [](const std::string& xml, std::initializer_list<std::string> parts) {
    expect_throw_with<sc::ScxmlError>([&] { sc::Statechart::parse(xml, "bad.scxml"); }, parts);
  };
  bad("<scxml><state id=\"a\">\n<transition event=\"x\" target=\"nowhere\"/></state></scxml>",
      {"bad.scxml:2:", "target 'nowhere'"});
  bad("<scxml><state id=\"a\"/>\n<state id=\"a\"/></scxml>", {"bad.scxml:2:", "'a' used twice"});
  bad("<scxml>\n<parallel id=\"p\"/></scxml>", {"bad.scxml:2:", "<parallel> is not supported"});
  bad("<scxml><state id=\"a\">\n<transition cond=\"1 +\" target=\"a\"/></state></scxml>",
      {":2:", "ends early"});
  bad("<scxml><state id=\"a\"><onentry>\n<send event=\"t\" delay=\"5 "
      "parsecs\"/></onentry></state></scxml>",
      {":2:", "delay '5 parsecs'"});
  bad("<scxml><state id=\"a\"><onentry>\n<assign location=\"x\" "
      "expr=\"1\"/></onentry></state></scxml>",
      {":2:", "no <data> declares"});
  bad("<scxml><state id=\"a\"><onentry><if cond=\"true\"><log/><else/>\n<assign location=\"x\" "
      "expr=\"1\"/></if></onentry></state></scxml>",
      {"bad.scxml:2:", "no <data> declares"});  // inside an <if> branch: the element's own line
  bad("<scxml datamodel=\"ecmascript\"><state id=\"a\"/></scxml>", {"datamodel 'ecmascript'"});
  bad("<scxml><state id=\"a\" initial=\"b\"/><state id=\"b\"/></scxml>",
      {"not a child of state 'a'"});
  bad("<scxml><state id=\"a\">", {"malformed XML"});
  bad("<notscxml/>", {"root element must be <scxml>"});
  expect_throw_with<sc::ScxmlError>([] { sc::Statechart::load("/nonexistent.scxml"); },
                                    {"cannot read"});
}

}  // namespace
