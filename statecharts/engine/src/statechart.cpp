#include <afford/statechart/statechart.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tinyxml2.h>

#include <afford/core/files.hpp>

namespace afford::statechart {

struct Statechart::Action {
  enum class Kind { raise, send, cancel, assign, log, if_ } kind;
  std::string event, target, type, id, location, label;
  std::optional<double> delay_s;
  std::optional<Expression> delay_expr, expr;
  std::vector<std::pair<std::string, Expression>> params;
  // if: (cond or none for else, actions) in order
  std::vector<std::pair<std::optional<Expression>, std::vector<std::shared_ptr<const Action>>>>
      branches;
  int line = 0;
};

bool event_matches(const std::string& descriptor, const std::string& name) {
  std::istringstream in(descriptor);
  std::string token;
  while (in >> token) {
    if (token == "*") return true;
    if (token.size() > 2 && token.compare(token.size() - 2, 2, ".*") == 0)
      token.resize(token.size() - 2);
    if (name == token) return true;
    if (name.size() > token.size() && name.compare(0, token.size(), token) == 0 &&
        name[token.size()] == '.')
      return true;
  }
  return false;
}

namespace {

// Delays above this are refused: the clock's nanoseconds overflow at 292 years ("10000000000s"
// fired at once); no timer of a robot's chart is longer than a day.
constexpr double kMaxDelayS = 86400.0;

// CSS2 time values as SCXML's delay uses them: "5s", "250ms", "1.5s" (at most kMaxDelayS).
std::optional<double> parse_delay(const std::string& s) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const std::string unit = s.substr(used);
  if (!(v >= 0) || v > kMaxDelayS) return std::nullopt;
  if (unit == "s") return v;
  if (unit == "ms") return v / 1000.0;
  return std::nullopt;
}

}  // namespace

class ScxmlParser {
 public:
  ScxmlParser(Statechart& c, std::string source) : c_(c), src_(std::move(source)) {}

  void parse(const std::string& xml) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
      throw ScxmlError(
          fmt::format("{}:{}: malformed XML: {}", src_, doc.ErrorLineNum(), doc.ErrorStr()));
    const auto* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "scxml")
      fail(root, "the root element must be <scxml>");
    if (const char* dm = root->Attribute("datamodel");
        dm && std::string(dm) != "afford" && std::string(dm) != "null")
      fail(root, fmt::format(
                     "datamodel '{}' is not supported (use \"afford\", docs/statecharts.md)", dm));
    c_.name_ = root->Attribute("name") ? root->Attribute("name") : "";
    for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = e->Name();
      if (n == "state" || n == "final")
        top_.push_back(state(e, -1));
      else if (n == "datamodel")
        datamodel(e);
      else
        unsupported(e, "<scxml>");
    }
    if (top_.empty()) fail(root, "a statechart needs at least one state");
    // Targets and initial attributes refer to ids: resolve them now that every state is known.
    for (auto& [state, t, id, line] : pending_targets_) {
      const int k = c_.find(id);
      if (k < 0)
        throw ScxmlError(
            fmt::format("{}:{}: transition target '{}' is not a state", src_, line, id));
      c_.states_[state].transitions[t].target = k;
    }
    for (auto& [state, id, line] : pending_initials_) {
      const int k = c_.find(id);
      if (k < 0 || !descendant(k, state))
        throw ScxmlError(fmt::format("{}:{}: initial '{}' is not a child of state '{}'", src_, line,
                                     id, c_.states_[state].id));
      c_.states_[state].initial = k;
    }
    if (const char* init = root->Attribute("initial")) {
      c_.initial_ = c_.find(init);
      if (c_.initial_ < 0) fail(root, fmt::format("initial '{}' is not a state", init));
    } else {
      c_.initial_ = top_.front();
    }
    for (auto& s : c_.states_)
      if (!s.children.empty() && s.initial < 0) s.initial = s.children.front();  // document order
  }

 private:
  [[noreturn]] void fail(const tinyxml2::XMLElement* e, const std::string& what) const {
    throw ScxmlError(fmt::format("{}:{}: {}", src_, e ? e->GetLineNum() : 0, what));
  }
  [[noreturn]] void unsupported(const tinyxml2::XMLElement* e, const std::string& in) const {
    fail(e, fmt::format("<{}> is not supported in {} (docs/statecharts.md lists the SCXML subset)",
                        e->Name(), in));
  }
  std::string attr(const tinyxml2::XMLElement* e, const char* name, bool required = false) const {
    const char* v = e->Attribute(name);
    if (!v && required) fail(e, fmt::format("<{}> needs the attribute '{}'", e->Name(), name));
    return v ? v : "";
  }
  Expression expression(const tinyxml2::XMLElement* e, const std::string& text) const {
    try {
      return Expression::parse(text);
    } catch (const ExpressionError& x) {
      fail(e, x.what());
    }
  }
  bool descendant(int k, int ancestor) const {
    for (int p = c_.states_[k].parent; p >= 0; p = c_.states_[p].parent)
      if (p == ancestor) return true;
    return false;
  }

  void datamodel(const tinyxml2::XMLElement* dm) {
    for (const auto* d = dm->FirstChildElement(); d; d = d->NextSiblingElement()) {
      if (std::string(d->Name()) != "data") unsupported(d, "<datamodel>");
      const auto id = attr(d, "id", true);
      for (const auto& [k, v] : c_.data_)
        if (k == id) fail(d, fmt::format("data '{}' declared twice", id));
      std::optional<Expression> x;
      if (d->Attribute("expr")) x = expression(d, attr(d, "expr"));
      c_.data_.emplace_back(id, x);
    }
  }

  int state(const tinyxml2::XMLElement* e, int parent) {
    const auto id = attr(e, "id", true);
    if (c_.find(id) >= 0) fail(e, fmt::format("state id '{}' used twice", id));
    const int k = static_cast<int>(c_.states_.size());
    c_.states_.emplace_back();
    c_.index_[id] = k;
    c_.states_[k].id = id;
    c_.states_[k].parent = parent;
    c_.states_[k].final = std::string(e->Name()) == "final";
    c_.states_[k].line = e->GetLineNum();
    if (parent >= 0) c_.states_[parent].children.push_back(k);
    if (const char* init = e->Attribute("initial"))
      pending_initials_.push_back({k, init, e->GetLineNum()});
    for (const auto* x = e->FirstChildElement(); x; x = x->NextSiblingElement()) {
      const std::string n = x->Name();
      if (c_.states_[k].final && n != "onentry" && n != "onexit") unsupported(x, "<final>");
      if (n == "state" || n == "final") {
        state(x, k);
      } else if (n == "transition") {
        transition(x, k);
      } else if (n == "onentry") {
        auto a = actions(x);
        c_.states_[k].on_entry.insert(c_.states_[k].on_entry.end(), a.begin(), a.end());
      } else if (n == "onexit") {
        auto a = actions(x);
        c_.states_[k].on_exit.insert(c_.states_[k].on_exit.end(), a.begin(), a.end());
      } else if (n == "initial") {
        const auto* t = x->FirstChildElement("transition");
        if (!t || !t->Attribute("target")) fail(x, "<initial> needs a <transition target=...>");
        pending_initials_.push_back({k, attr(t, "target"), t->GetLineNum()});
      } else {
        unsupported(x, "<" + std::string(e->Name()) + ">");
      }
    }
    return k;
  }

  void transition(const tinyxml2::XMLElement* e, int state) {
    Statechart::Transition t;
    t.line = e->GetLineNum();
    std::istringstream ev(attr(e, "event"));
    for (std::string tok; ev >> tok;) t.events.push_back(tok);
    if (e->Attribute("cond")) t.cond = expression(e, attr(e, "cond"));
    const auto type = attr(e, "type");
    if (!type.empty() && type != "internal" && type != "external")
      fail(e, fmt::format("transition type '{}' (internal or external)", type));
    t.internal = type == "internal";
    const auto target = attr(e, "target");
    if (target.find(' ') != std::string::npos) fail(e, "one target per transition is supported");
    t.actions = actions(e);
    auto& ts = c_.states_[state].transitions;
    if (!target.empty())
      pending_targets_.push_back({state, static_cast<int>(ts.size()), target, t.line});
    ts.push_back(std::move(t));
  }

  std::vector<std::shared_ptr<const Statechart::Action>> actions(
      const tinyxml2::XMLElement* parent) {
    return action_run(parent->FirstChildElement(), false);
  }

  static bool is_branch(const tinyxml2::XMLElement* e) {
    const std::string n = e->Name();
    return n == "elseif" || n == "else";
  }

  // The actions from `e` on through its siblings; inside an <if>, up to its next <elseif>/<else>.
  std::vector<std::shared_ptr<const Statechart::Action>> action_run(const tinyxml2::XMLElement* e,
                                                                    bool in_if) {
    std::vector<std::shared_ptr<const Statechart::Action>> out;
    for (; e && !(in_if && is_branch(e)); e = e->NextSiblingElement()) {
      const std::string n = e->Name();
      auto a = std::make_shared<Statechart::Action>();
      a->line = e->GetLineNum();
      if (n == "raise") {
        a->kind = Statechart::Action::Kind::raise;
        a->event = attr(e, "event", true);
      } else if (n == "send") {
        a->kind = Statechart::Action::Kind::send;
        a->event = attr(e, "event", true);
        a->target = attr(e, "target");
        a->type = attr(e, "type");
        a->id = attr(e, "id");
        if (e->Attribute("delay")) {
          a->delay_s = parse_delay(attr(e, "delay"));
          if (!a->delay_s)
            fail(e, fmt::format("delay '{}' (give e.g. \"5s\" or \"250ms\", at most a day)",
                                attr(e, "delay")));
        }
        if (e->Attribute("delayexpr")) a->delay_expr = expression(e, attr(e, "delayexpr"));
        for (const auto* p = e->FirstChildElement(); p; p = p->NextSiblingElement()) {
          if (std::string(p->Name()) != "param") unsupported(p, "<send>");
          a->params.emplace_back(attr(p, "name", true), expression(p, attr(p, "expr", true)));
        }
      } else if (n == "cancel") {
        a->kind = Statechart::Action::Kind::cancel;
        a->id = attr(e, "sendid", true);
      } else if (n == "assign") {
        a->kind = Statechart::Action::Kind::assign;
        a->location = attr(e, "location", true);
        bool declared = false;
        for (const auto& [k, v] : c_.data_) declared |= k == a->location;
        if (!declared)
          fail(e, fmt::format("assign to '{}', which no <data> declares", a->location));
        a->expr = expression(e, attr(e, "expr", true));
      } else if (n == "log") {
        a->kind = Statechart::Action::Kind::log;
        a->label = attr(e, "label");
        if (e->Attribute("expr")) a->expr = expression(e, attr(e, "expr"));
      } else if (n == "if") {
        a->kind = Statechart::Action::Kind::if_;
        // Children up to the first <elseif>/<else> belong to the first branch, and so on.
        std::optional<Expression> cond = expression(e, attr(e, "cond", true));
        for (const auto* c = e->FirstChildElement();;) {
          a->branches.emplace_back(cond, action_run(c, true));
          while (c && !is_branch(c)) c = c->NextSiblingElement();
          if (!c) break;
          cond = std::string(c->Name()) == "elseif"
                     ? std::optional<Expression>(expression(c, attr(c, "cond", true)))
                     : std::nullopt;
          c = c->NextSiblingElement();
        }
      } else {
        unsupported(e, "executable content");
      }
      out.push_back(a);
    }
    return out;
  }

  Statechart& c_;
  std::string src_;
  std::vector<int> top_;
  struct PendingTarget {
    int state, transition;
    std::string id;
    int line;
  };
  std::vector<PendingTarget> pending_targets_;
  struct PendingInitial {
    int state;
    std::string id;
    int line;
  };
  std::vector<PendingInitial> pending_initials_;
};

int Statechart::find(const std::string& id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

std::shared_ptr<const Statechart> Statechart::parse(const std::string& xml,
                                                    const std::string& source) {
  auto c = std::shared_ptr<Statechart>(new Statechart());
  c->source_ = source;
  ScxmlParser(*c, source).parse(xml);
  return c;
}

std::shared_ptr<const Statechart> Statechart::load(const std::string& path) {
  std::string xml;
  try {
    xml = files::read_input(path, files::kMaxTextBytes, "statechart");
  } catch (const files::FileError& e) {
    throw ScxmlError(e.what());
  }
  return parse(xml, path);
}

// ---------------------------------------------------------------------------------------------

Session::Session(std::shared_ptr<const Statechart> chart, Hooks hooks)
    : chart_(std::move(chart)), hooks_(std::move(hooks)) {}

const Value* Session::data(const std::string& id) const {
  const auto it = data_.find(id);
  return it == data_.end() ? nullptr : &it->second;
}

bool Session::in(const std::string& id) const {
  const int k = chart_->find(id);
  if (k < 0) return false;
  for (int s = atomic_; s >= 0; s = chart_->states()[s].parent)
    if (s == k) return true;
  return false;
}

std::vector<std::string> Session::active() const {
  std::vector<std::string> out;
  for (int s = atomic_; s >= 0; s = chart_->states()[s].parent)
    out.push_back(chart_->states()[s].id);
  std::reverse(out.begin(), out.end());
  return out;
}

std::optional<Session::Clock::time_point> Session::next_timer() const {
  if (timers_.empty()) return std::nullopt;
  return std::min_element(timers_.begin(), timers_.end(),
                          [](const Timer& a, const Timer& b) { return a.due < b.due; })
      ->due;
}

Value Session::eval(const Expression& x, const Event* e) {
  Value name, scratch;
  Scope scope;
  scope.lookup = [&](const std::string& n) -> const Value* {
    if (n == "_event.name") {
      if (!e) return nullptr;
      name = e->name;
      return &name;
    }
    if (n.rfind("_event.data.", 0) == 0) {
      if (!e) return nullptr;
      const auto it = e->data.find(n.substr(12));
      return it == e->data.end() ? nullptr : &it->second;
    }
    return data(n);
  };
  scope.in_state = [&](const std::string& s) { return in(s); };
  return x.evaluate(scope);
}

bool Session::eval_cond(const Expression& c, const Event* e) {
  try {
    return truthy(eval(c, e));
  } catch (const ExpressionError& x) {
    // W3C SCXML 5.9.1: a condition that cannot be evaluated is false, and error.execution is
    // raised.
    internal_.push_back(
        {"error.execution", {{"message", std::string(x.what())}}, Event::Origin::internal});
    return false;
  }
}

void Session::start(Clock::time_point now) {
  for (const auto& [id, x] : chart_->data()) {
    if (data_.count(id)) continue;  // set by the host before start: its value wins
    if (!x) {
      data_[id] = 0.0;
      continue;
    }
    try {
      data_[id] = eval(*x, nullptr);
    } catch (const ExpressionError& err) {
      data_[id] = 0.0;
      internal_.push_back(
          {"error.execution", {{"message", std::string(err.what())}}, Event::Origin::internal});
    }
  }
  running_ = true;
  enter(chart_->initial(), nullptr, now);
  if (hooks_.transition) hooks_.transition("", chart_->states()[chart_->initial()].id, "");
  if (hooks_.configuration) hooks_.configuration(active());
  run(now);
}

void Session::submit(Event e, Clock::time_point now) {
  if (!running_) return;
  e.origin = Event::Origin::external;
  external_.push_back(std::move(e));
  run(now);
}

void Session::advance(Clock::time_point now) {
  if (!running_) return;
  std::stable_sort(timers_.begin(), timers_.end(), [](const Timer& a, const Timer& b) {
    return a.due < b.due || (a.due == b.due && a.order < b.order);
  });
  size_t fired = 0;
  for (; fired < timers_.size() && timers_[fired].due <= now; ++fired) {
    const auto& t = timers_[fired];
    external_.push_back(t.event);
  }
  timers_.erase(timers_.begin(), timers_.begin() + static_cast<long>(fired));
  run(now);
}

const Statechart::Transition* Session::select(const Event* e, int* source) {
  for (int s = atomic_; s >= 0; s = chart_->states()[s].parent) {
    for (const auto& t : chart_->states()[s].transitions) {
      if (e == nullptr ? !t.events.empty() : t.events.empty()) continue;
      if (e) {
        bool m = false;
        for (const auto& d : t.events) m |= event_matches(d, e->name);
        if (!m) continue;
      }
      if (t.cond && !eval_cond(*t.cond, e)) continue;
      *source = s;
      return &t;
    }
  }
  return nullptr;
}

void Session::run(Clock::time_point now) {
  // A macrostep: eventless transitions first, then internal events, then one external event.
  for (int guard = 0; running_; ++guard) {
    if (guard > kMaxMicrosteps) {  // a chart that never settles (an eventless loop) must not hang
      failure_ = fmt::format(
          "statechart '{}' did not settle after {} microsteps (an eventless loop?); stopped in {}",
          chart_->name(), kMaxMicrosteps, fmt::join(active(), "/"));
      if (hooks_.log) hooks_.log("error", failure_);
      running_ = false;
      break;
    }
    int source = -1;
    if (const auto* t = select(nullptr, &source)) {
      microstep(*t, source, nullptr, now);
      continue;
    }
    std::vector<Event>* queue = !internal_.empty()   ? &internal_
                                : !external_.empty() ? &external_
                                                     : nullptr;
    if (!queue) break;
    const Event e = queue->front();
    queue->erase(queue->begin());
    if (const auto* t = select(&e, &source)) microstep(*t, source, &e, now);
  }
}

void Session::microstep(const Statechart::Transition& t, int source, const Event* e,
                        Clock::time_point now) {
  const auto& S = chart_->states();
  const std::string event = e ? e->name : "";
  if (t.target < 0) {  // targetless: only its actions
    execute(t.actions, e, now);
    if (hooks_.transition) hooks_.transition(S[source].id, "", event);
    return;
  }
  auto is_ancestor = [&](int a, int k) {  // a is a proper ancestor of k
    for (int p = S[k].parent; p >= 0; p = S[p].parent)
      if (p == a) return true;
    return false;
  };
  // The transition's domain: the innermost compound state that is a proper ancestor of the source
  // and an ancestor of the target (or the source itself for an internal transition into it).
  int domain = -1;
  if (t.internal && !S[source].atomic() && is_ancestor(source, t.target)) {
    domain = source;
  } else {
    for (int p = S[source].parent; p >= 0; p = S[p].parent)
      if (is_ancestor(p, t.target)) {
        domain = p;
        break;
      }
  }
  // Exit the active states below the domain, innermost first.
  for (int s = atomic_; s >= 0 && s != domain; s = S[s].parent) {
    execute(S[s].on_exit, e, now);
    atomic_ = S[s].parent;
  }
  execute(t.actions, e, now);
  // Enter from below the domain down to the target, then its default descendants.
  std::vector<int> path;
  for (int s = t.target; s >= 0 && s != domain; s = S[s].parent) path.push_back(s);
  std::reverse(path.begin(), path.end());
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    atomic_ = path[i];
    execute(S[path[i]].on_entry, e, now);
  }
  enter(t.target, e, now);
  if (hooks_.transition) hooks_.transition(S[source].id, S[t.target].id, event);
  if (hooks_.configuration) hooks_.configuration(active());
}

void Session::enter(int k, const Event* e, Clock::time_point now) {
  const auto& S = chart_->states();
  atomic_ = k;
  execute(S[k].on_entry, e, now);
  if (S[k].final) {
    if (S[k].parent < 0) {
      running_ = false;  // a top-level final state ends the session
    } else {
      internal_.push_back({"done.state." + S[S[k].parent].id, {}, Event::Origin::internal});
    }
    return;
  }
  if (!S[k].atomic()) enter(S[k].initial, e, now);
}

void Session::execute(const std::vector<std::shared_ptr<const Statechart::Action>>& actions,
                      const Event* e, Clock::time_point now) {
  using Kind = Statechart::Action::Kind;
  for (const auto& ap : actions) {
    const auto& a = *ap;
    try {
      switch (a.kind) {
        case Kind::raise:
          internal_.push_back({a.event, {}, Event::Origin::internal});
          break;
        case Kind::send: {
          Event ev{a.event, {}, Event::Origin::external};
          for (const auto& [name, x] : a.params) ev.data[name] = eval(x, e);
          double delay = a.delay_s.value_or(0.0);
          if (a.delay_expr) {
            const Value d = eval(*a.delay_expr, e);
            if (const auto* s = std::get_if<double>(&d); s && *s <= kMaxDelayS) {
              delay = *s;
            } else if (const auto v = parse_delay(to_string(d))) {
              delay = *v;
            } else {
              throw ExpressionError(
                  fmt::format("delayexpr '{}' gave '{}', not a time of at most {} s",
                              a.delay_expr->text(), to_string(d), kMaxDelayS));
            }
          }
          const bool self = a.target.empty() || a.target == "#_internal";
          if (!self) {
            Send s{a.event, a.target, a.type, ev.data};
            // External sends go out at once (a delay on them is not supported: the host times
            // them).
            if (!hooks_.send || !hooks_.send(s))
              internal_.push_back(
                  {"error.communication", {{"event", a.event}}, Event::Origin::internal});
          } else if (a.target == "#_internal" && delay <= 0) {
            ev.origin = Event::Origin::internal;
            internal_.push_back(std::move(ev));
          } else if (delay <= 0) {
            external_.push_back(std::move(ev));
          } else {
            ev.origin = Event::Origin::delayed;
            timers_.push_back({now + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(delay)),
                               timer_order_++, a.id, std::move(ev)});
          }
          break;
        }
        case Kind::cancel:
          timers_.erase(std::remove_if(timers_.begin(), timers_.end(),
                                       [&](const Timer& t) { return t.id == a.id; }),
                        timers_.end());
          break;
        case Kind::assign:
          data_[a.location] = eval(*a.expr, e);
          break;
        case Kind::log:
          if (hooks_.log) hooks_.log(a.label, a.expr ? to_string(eval(*a.expr, e)) : std::string());
          break;
        case Kind::if_:
          for (const auto& [cond, body] : a.branches) {
            if (!cond || eval_cond(*cond, e)) {
              execute(body, e, now);
              break;
            }
          }
          break;
      }
    } catch (const ExpressionError& x) {
      // W3C SCXML: an error in executable content raises error.execution and ends that block.
      internal_.push_back(
          {"error.execution",
           {{"message", fmt::format("{}:{}: {}", chart_->source(), a.line, x.what())}},
           Event::Origin::internal});
      return;
    }
  }
}

}  // namespace afford::statechart
