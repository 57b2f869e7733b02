#pragma once
// Statecharts as SCXML files (W3C SCXML 1.0, a documented subset: docs/statecharts.md), read
// with tinyxml2 and run by a small interpreter. The model (Statechart) is immutable and shared;
// a Session is one run of it with its configuration, data, event queues and timers. No threads,
// no clock of its own: the caller feeds events and the time, so runs are deterministic and a
// component can drive a session from its DDS callbacks.
//
// Supported: <scxml initial name datamodel="afford">, <datamodel><data id expr/>, <state id
// initial> (nested), <initial><transition target/></initial>, <final id>, <transition event cond
// target type="internal|external">, <onentry>/<onexit> with <raise event>, <send event
// delay|delayexpr id target type> (+ <param name expr>), <cancel sendid>, <assign location expr>,
// <log label expr>, <if cond>/<elseif cond>/<else>. Events "done.state.ID" when a compound state
// reaches its final child, "error.execution" when an expression fails at run time.
// Not (yet): <parallel>, <history>, <invoke>, <foreach>, <script>, multiple targets.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <afford/statechart/expression.hpp>

namespace afford::statechart {

/// A malformed or unsupported SCXML file; the message names file and line.
class ScxmlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Event {
  std::string name;
  std::map<std::string, Value> data;
  enum class Origin { external, internal, delayed } origin = Origin::external;
};

/// True when `descriptor` (an SCXML event attribute: space-separated tokens, "*", prefixes such
/// as "error" matching "error.execution") matches the event name.
bool event_matches(const std::string& descriptor, const std::string& name);

class Statechart {
 public:
  /// Parses an SCXML file. Throws ScxmlError naming file, line and fault (unknown target,
  /// duplicate id, unsupported element, bad expression...).
  static std::shared_ptr<const Statechart> load(const std::string& path);
  static std::shared_ptr<const Statechart> parse(const std::string& xml, const std::string& source);

  struct Action;  // executable content
  struct Transition {
    std::vector<std::string> events;  // empty: eventless
    std::optional<Expression> cond;
    int target = -1;  // state index; -1: targetless (internal, no exit/entry)
    bool internal = false;
    std::vector<std::shared_ptr<const Action>> actions;
    int line = 0;
  };
  struct State {
    std::string id;
    int parent = -1;  // -1: the <scxml> root
    std::vector<int> children;
    int initial = -1;  // child entered by default (compound states)
    bool final = false;
    std::vector<Transition> transitions;
    std::vector<std::shared_ptr<const Action>> on_entry, on_exit;
    int line = 0;
    bool atomic() const { return children.empty(); }
  };

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::vector<State>& states() const { return states_; }
  int initial() const { return initial_; }  ///< top-level state entered at start
  int find(const std::string& id) const;    ///< -1 if none
  const std::vector<std::pair<std::string, std::optional<Expression>>>& data() const {
    return data_;
  }

 private:
  friend class ScxmlParser;
  std::string name_, source_;
  std::vector<State> states_;
  std::unordered_map<std::string, int> index_;  // state id -> index (a chart may have 10^5)
  int initial_ = -1;
  std::vector<std::pair<std::string, std::optional<Expression>>> data_;
};

/// Something a running statechart does outside itself.
struct Send {
  std::string event;
  std::string target;  ///< "" or "#_internal" are handled by the session; anything else: the host
  std::string type;    ///< e.g. "afford" (the component decides what it means)
  std::map<std::string, Value> params;
};

class Session {
 public:
  using Clock = std::chrono::steady_clock;
  struct Hooks {
    /// A <send> to an external target (a service call, a command topic...). Returning false
    /// raises "error.communication".
    std::function<bool(const Send&)> send;
    /// After every macrostep that changed the configuration: the active states, outermost first.
    std::function<void(const std::vector<std::string>& active)> configuration;
    /// Every transition taken: source, target ("" if targetless), the event ("" if eventless).
    std::function<void(const std::string& from, const std::string& to, const std::string& event)>
        transition;
    std::function<void(const std::string& label, const std::string& text)> log;
  };

  Session(std::shared_ptr<const Statechart> chart, Hooks hooks = {});

  /// Enters the initial configuration at time `now`.
  void start(Clock::time_point now);
  /// Queues an external event and runs to stability.
  void submit(Event e, Clock::time_point now);
  /// Fires delayed sends due by `now` and runs to stability.
  void advance(Clock::time_point now);
  /// When the next delayed send is due (nullopt: none pending).
  std::optional<Clock::time_point> next_timer() const;

  bool running() const { return running_; }  ///< false once a top-level <final> was entered
  /// Why the session stopped without reaching a final state ("" if it did not): an eventless loop
  /// that never settles is cut after kMaxMicrosteps.
  const std::string& failure() const { return failure_; }
  static constexpr int kMaxMicrosteps = 100000;
  bool in(const std::string& id) const;
  std::vector<std::string> active() const;  ///< outermost first
  /// Data model values (set by <data> and <assign>; the host may set them too: values set before
  /// start() replace the <data> expressions).
  const Value* data(const std::string& id) const;
  void set_data(const std::string& id, Value v) { data_[id] = std::move(v); }

 private:
  void run(Clock::time_point now);
  void microstep(const Statechart::Transition& t, int source, const Event* e,
                 Clock::time_point now);
  void enter(int state, const Event* e, Clock::time_point now);
  void execute(const std::vector<std::shared_ptr<const Statechart::Action>>& actions,
               const Event* e, Clock::time_point now);
  const Statechart::Transition* select(const Event* e, int* source);
  bool eval_cond(const Expression& c, const Event* e);
  Value eval(const Expression& x, const Event* e);
  std::vector<int> active_states_;  // outermost first, a chain to the active atomic state
  std::shared_ptr<const Statechart> chart_;
  Hooks hooks_;
  std::map<std::string, Value> data_;
  std::vector<Event> internal_, external_;
  struct Timer {
    Clock::time_point due;
    uint64_t order;
    std::string id;
    Event event;
  };
  std::vector<Timer> timers_;
  uint64_t timer_order_ = 0;
  bool running_ = false;
  std::string failure_;
  int atomic_ = -1;
};

}  // namespace afford::statechart
