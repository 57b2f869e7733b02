#pragma once
// The topics every running statechart publishes (afford-statechart, afford-verify): its active
// configuration (StatechartState, keyed by instance) and every transition (StatechartTransition),
// so that an experiment can be followed with `afford topic echo afford/statechart/transitions`.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <afford/core/node.hpp>
#include <afford/core/params.hpp>
#include <afford/core/qos.hpp>
#include <afford/msg/statechart_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/statechart/statechart.hpp>

namespace afford::statechart {

/// The `data` parameter of a chart component: "name=value" items, each naming a <data> of the
/// chart; a value is a number where it parses as one, true/false, else text. Throws
/// ParameterError naming the item at fault.
inline std::vector<std::pair<std::string, Value>> parse_data(
    const Statechart& chart, const std::vector<std::string>& items) {
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& d : items) {
    const auto eq = d.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ParameterError(fmt::format("data '{}': give name=value", d));
    const auto name = d.substr(0, eq);
    bool declared = false;
    for (const auto& [k, v] : chart.data()) declared |= k == name;
    if (!declared)
      throw ParameterError(
          fmt::format("data '{}': {} declares no <data id=\"{}\">", d, chart.source(), name));
    const auto text = d.substr(eq + 1);
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (!text.empty() && end && *end == '\0')
      out.emplace_back(name, x);
    else if (text == "true" || text == "false")
      out.emplace_back(name, text == "true");
    else
      out.emplace_back(name, text);
  }
  return out;
}

/// An event for the chart instance `instance` from its message, or nullopt when the message is for
/// another instance ("" = every one).
inline std::optional<Event> event_from_msg(const msg::StatechartEvent& m,
                                           const std::string& instance) {
  if (!m.statechart().empty() && m.statechart() != instance) return std::nullopt;
  Event e{m.name(), {}};
  for (const auto& d : m.data())
    e.data[d.name()] = d.is_text() ? Value(d.text()) : Value(d.number());
  return e;
}

class ChartTopics {
 public:
  ChartTopics(Node& node, std::string instance, std::string document,
              const std::string& state_topic, const std::string& transitions_topic)
      : instance_(std::move(instance)), document_(std::move(document)) {
    state_pub_ = node.publish<msg::StatechartState>(state_topic, Qos::state());
    transition_pub_ = node.publish<msg::StatechartTransition>(transitions_topic, Qos::events());
  }

  /// For Session::Hooks::transition: the transition is published by the next publish().
  void on_transition(const std::string& from, const std::string& to, const std::string& event) {
    ++transitions_;
    last_event_ = event;
    msg::StatechartTransition m;
    msg::stamp(m.header(), transitions_);
    m.statechart(instance_);
    m.source(from);
    m.target(to);
    m.event(event);
    pending_.push_back(std::move(m));
  }

  /// Publishes the pending transitions (with the configuration after them) and the state, if
  /// anything changed since the last call.
  void publish(const Session& session) {
    if (pending_.empty() && published_once_) return;
    const auto active = session.active();
    for (auto& t : pending_) {
      t.active(active);
      transition_pub_.publish(t);
    }
    pending_.clear();
    msg::StatechartState st;
    st.statechart(instance_);
    msg::stamp(st.header(), transitions_);
    st.document(document_);
    st.active(active);
    st.running(session.running());
    st.transitions(transitions_);
    st.last_event(last_event_);
    state_pub_.publish(st);
    published_once_ = true;
  }

  /// The last transitions must reach their readers before the writers go (a component that ends).
  void flush(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
    transition_pub_.flush(timeout);
    state_pub_.flush(timeout);
  }

 private:
  std::string instance_, document_, last_event_;
  Publisher<msg::StatechartState> state_pub_;
  Publisher<msg::StatechartTransition> transition_pub_;
  std::vector<msg::StatechartTransition> pending_;
  uint64_t transitions_ = 0;
  bool published_once_ = false;
};

}  // namespace afford::statechart
