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

#include "chart_topics.hpp"

namespace {

namespace sc = afford::statechart;
using Clock = sc::Session::Clock;

class StatechartComponent final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    file_ = p.declare<std::string>(
        "chart", "", "SCXML file to run", {.custom = [](const std::string& s) {
          return s.empty() ? std::string("give an SCXML file") : std::string();
        }});
    const auto data = p.declare<std::vector<std::string>>(
        "data", {}, "initial values of the chart's <data> (name=value), after their expressions");
    const auto events_topic = p.declare<std::string>("events_topic", "afford/statechart/events",
                                                     "events in (StatechartEvent)");
    const auto wrench_topic = p.declare<std::string>(
        "wrench_topic", "", "WrenchStamped topic whose samples become 'wrench' events");
    const auto state_topic =
        p.declare<std::string>("state_topic", "afford/statechart/state", "configuration out");
    const auto transitions_topic = p.declare<std::string>(
        "transitions_topic", "afford/statechart/transitions", "transitions out");
    try {
      chart_ = sc::Statechart::load(file_);
    } catch (const sc::ScxmlError& e) {
      throw afford::ParameterError(e.what());
    }
    data_overrides_ = sc::parse_data(*chart_, data);
    name_ = ctx.name();
    topics_ =
        std::make_unique<sc::ChartTopics>(ctx.node(), name_, file_, state_topic, transitions_topic);
    events_sub_ = ctx.node().subscribe<afford::msg::StatechartEvent>(
        events_topic,
        [this](const afford::msg::StatechartEvent& m) {
          if (auto e = sc::event_from_msg(m, name_)) post(std::move(*e));
        },
        afford::Qos::events());
    if (!wrench_topic.empty()) {
      wrench_sub_ = ctx.node().subscribe<afford::msg::WrenchStamped>(
          wrench_topic,
          [this](const afford::msg::WrenchStamped& m) {
            const auto w = afford::msg::from_msg(m.wrench());
            post({"wrench",
                  {{"fx", w[0]},
                   {"fy", w[1]},
                   {"fz", w[2]},
                   {"tx", w[3]},
                   {"ty", w[4]},
                   {"tz", w[5]},
                   {"force", w.head<3>().norm()}}});
          },
          afford::Qos::sensor(50));
    }
    AFFORD_LOG_INFO("statechart '{}' from {} ({} states)", chart_->name(), file_,
                    chart_->states().size());
  }

  void run(afford::ComponentContext& ctx) override {
    sc::Session::Hooks hooks;
    hooks.log = [](const std::string& label, const std::string& text) {
      AFFORD_LOG_INFO("[{}] {}", label, text);
    };
    hooks.transition = [this](const std::string& from, const std::string& to,
                              const std::string& event) {
      topics_->on_transition(from, to, event);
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
    topics_->publish(session);
    while (!ctx.stop_requested() && session.running()) {
      const auto deadline =
          session.next_timer().value_or(Clock::now() + std::chrono::milliseconds(100));
      cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(100)),
                     [&] { return !queue_.empty(); });
      while (!queue_.empty()) {
        auto e = std::move(queue_.front());
        queue_.pop_front();
        session.submit(std::move(e), Clock::now());
      }
      session.advance(Clock::now());
      topics_->publish(session);
    }
    topics_->flush();
    // A chart stopped by the engine (an eventless loop) is an error, not a finish.
    if (!session.failure().empty()) throw std::runtime_error(session.failure());
    if (!session.running())
      AFFORD_LOG_INFO("statechart finished in {}", fmt::join(session.active(), "/"));
  }

 private:
  void post(sc::Event e) {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(e));
    cv_.notify_one();
  }

  std::string file_, name_;
  std::shared_ptr<const sc::Statechart> chart_;
  std::vector<std::pair<std::string, sc::Value>> data_overrides_;
  std::unique_ptr<sc::ChartTopics> topics_;
  afford::Subscription events_sub_, wrench_sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<sc::Event> queue_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-statechart",
      "Runs an SCXML statechart; events from DDS, its states and transitions to DDS",
      [] { return std::make_unique<StatechartComponent>(); });
}
