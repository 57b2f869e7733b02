// afford-statechart: runs an SCXML statechart as a component. Events come from DDS: the events
// topic (operator commands such as "stop", results of other components) and, optionally, a wrench
// topic (every sample becomes an event "wrench" with fx..tz and force = |F|). The active state
// configuration and every transition are published, so an experiment can be followed live with
// `afford topic echo afford/statechart/transitions` and logged.
#include <condition_variable>
#include <deque>
#include <mutex>

#include <fmt/ranges.h>

#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/msg/common_traits.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/statechart_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/statechart/statechart.hpp>

namespace {

namespace sc = afford::statechart;
using Clock = sc::Session::Clock;


// "name=value": a number where it parses as one, else text.
sc::Value parse_value(const std::string& text) {
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0') return d;
  if (text == "true") return true;
  if (text == "false") return false;
  return text;
}

class StatechartComponent final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    file_ = p.declare<std::string>("chart", "", "SCXML file to run", {.custom = [](const std::string& s) {
                                      return s.empty() ? std::string("give an SCXML file") : std::string();
                                    }});
    const auto data = p.declare<std::vector<std::string>>(
        "data", {}, "initial values of the chart's <data> (name=value), after their expressions");
    const auto events_topic =
        p.declare<std::string>("events_topic", "afford/statechart/events", "events in (StatechartEvent)");
    const auto wrench_topic =
        p.declare<std::string>("wrench_topic", "", "WrenchStamped topic whose samples become 'wrench' events");
    const auto state_topic = p.declare<std::string>("state_topic", "afford/statechart/state", "configuration out");
    const auto transitions_topic =
        p.declare<std::string>("transitions_topic", "afford/statechart/transitions", "transitions out");
    try {
      chart_ = sc::Statechart::load(file_);
    } catch (const sc::ScxmlError& e) {
      throw afford::ParameterError(e.what());
    }
    for (const auto& d : data) {
      const auto eq = d.find('=');
      if (eq == std::string::npos || eq == 0)
        throw afford::ParameterError(fmt::format("data '{}': give name=value", d));
      const auto name = d.substr(0, eq);
      bool declared = false;
      for (const auto& [k, v] : chart_->data()) declared |= k == name;
      if (!declared)
        throw afford::ParameterError(fmt::format("data '{}': {} declares no <data id=\"{}\">", d, file_, name));
      data_overrides_.emplace_back(name, parse_value(d.substr(eq + 1)));
    }
    name_ = ctx.name();
    state_pub_ = ctx.node().publish<afford::msg::StatechartState>(state_topic, afford::Qos::state());
    transition_pub_ =
        ctx.node().publish<afford::msg::StatechartTransition>(transitions_topic, afford::Qos::events());
    events_sub_ = ctx.node().subscribe<afford::msg::StatechartEvent>(
        events_topic,
        [this](const afford::msg::StatechartEvent& m) {
          if (!m.statechart().empty() && m.statechart() != name_) return;
          sc::Event e{m.name(), {}};
          for (const auto& d : m.data()) e.data[d.name()] = d.is_text() ? sc::Value(d.text()) : sc::Value(d.number());
          post(std::move(e));
        },
        afford::Qos::events());
    if (!wrench_topic.empty()) {
      wrench_sub_ = ctx.node().subscribe<afford::msg::WrenchStamped>(
          wrench_topic,
          [this](const afford::msg::WrenchStamped& m) {
            const auto w = afford::msg::from_msg(m.wrench());
            post({"wrench",
                  {{"fx", w[0]}, {"fy", w[1]}, {"fz", w[2]}, {"tx", w[3]}, {"ty", w[4]}, {"tz", w[5]},
                   {"force", w.head<3>().norm()}}});
          },
          afford::Qos::sensor(50));
    }
    AFFORD_LOG_INFO("statechart '{}' from {} ({} states)", chart_->name(), file_, chart_->states().size());
  }

  void run(afford::ComponentContext& ctx) override {
    sc::Session::Hooks hooks;
    hooks.log = [](const std::string& label, const std::string& text) { AFFORD_LOG_INFO("[{}] {}", label, text); };
    hooks.transition = [this](const std::string& from, const std::string& to, const std::string& event) {
      ++transitions_;
      last_event_ = event;
      afford::msg::StatechartTransition m;
      afford::msg::stamp(m.header(), transitions_);
      m.statechart(name_);
      m.source(from);
      m.target(to);
      m.event(event);
      pending_transitions_.push_back(std::move(m));
    };
    hooks.send = [](const sc::Send& s) {
      // Actions of other components are bound by the statecharts that need them (verification);
      // a generic chart has none: the send fails and the chart sees error.communication.
      AFFORD_LOG_WARN("send '{}' to '{}': this component has no binding for it", s.event, s.target);
      return false;
    };
    sc::Session session(chart_, hooks);
    for (const auto& [k, v] : data_overrides_) session.set_data(k, v);
    std::unique_lock lock(mutex_);
    session.start(Clock::now());
    publish(session);
    while (!ctx.stop_requested() && session.running()) {
      const auto deadline = session.next_timer().value_or(Clock::now() + std::chrono::milliseconds(100));
      cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(100)),
                     [&] { return !queue_.empty(); });
      while (!queue_.empty()) {
        auto e = std::move(queue_.front());
        queue_.pop_front();
        session.submit(std::move(e), Clock::now());
      }
      session.advance(Clock::now());
      publish(session);
    }
    if (!session.running()) AFFORD_LOG_INFO("statechart finished in {}", fmt::join(session.active(), "/"));
    // The last transitions must reach their readers before the writers go.
    transition_pub_.flush(kFlushTimeout);
    state_pub_.flush(kFlushTimeout);
  }

 private:
  static constexpr std::chrono::milliseconds kFlushTimeout{2000};

  void post(sc::Event e) {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(e));
    cv_.notify_one();
  }

  // Called with mutex_ held, after the session ran.
  void publish(const sc::Session& session) {
    if (pending_transitions_.empty() && published_once_) return;
    const auto active = session.active();
    for (auto& t : pending_transitions_) {
      t.active(active);
      transition_pub_.publish(t);
    }
    pending_transitions_.clear();
    afford::msg::StatechartState st;
    st.statechart(name_);
    afford::msg::stamp(st.header(), transitions_);
    st.document(file_);
    st.active(active);
    st.running(session.running());
    st.transitions(transitions_);
    st.last_event(last_event_);
    state_pub_.publish(st);
    published_once_ = true;
  }

  std::string file_, name_, last_event_;
  std::shared_ptr<const sc::Statechart> chart_;
  std::vector<std::pair<std::string, sc::Value>> data_overrides_;
  afford::Publisher<afford::msg::StatechartState> state_pub_;
  afford::Publisher<afford::msg::StatechartTransition> transition_pub_;
  afford::Subscription events_sub_, wrench_sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<sc::Event> queue_;
  std::vector<afford::msg::StatechartTransition> pending_transitions_;
  uint64_t transitions_ = 0;
  bool published_once_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(argc, argv, "afford-statechart",
                               "Runs an SCXML statechart; events from DDS, its states and transitions to DDS",
                               [] { return std::make_unique<StatechartComponent>(); });
}
