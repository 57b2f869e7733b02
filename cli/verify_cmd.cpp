// afford verify [IDS...]: a VerificationRequest to afford-verify, then its results as they come.
// afford statechart send EVENT [name=value...]: a StatechartEvent (operator commands such as
// "stop").
#include "verify_cmd.hpp"

#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/msg/statechart_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/msg/verification_traits.hpp>
#include <afford/statechart/statechart.hpp>

#include "cli_node.hpp"
#include "validators.hpp"

namespace afford::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Waits for a reader of the publisher's topic (bounded, Ctrl-C ends it); false if none came.
template <class T>
bool wait_for_reader(Publisher<T>& pub, double wait_s, const std::atomic<bool>& stop) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(wait_s);
  while (Clock::now() < deadline && !stop) {
    if (pub.wait_for_subscriptions(1, std::chrono::milliseconds(100))) return true;
  }
  return false;
}

struct VerifyOptions {
  std::vector<uint32_t> ids;
  int count = 0;
  double wait_s = 10.0, timeout_s = 600.0;
};

// What afford-verify said it waits for: "wrench (afford/ft/wrench: none yet), ..." ("" when
// nothing).
std::string missing(const msg::VerificationInputs& m) {
  std::vector<std::string> out;
  for (const auto& i : m.inputs())
    if (!i.ready()) out.push_back(fmt::format("{} ({}: {})", i.name(), i.source(), i.detail()));
  return fmt::format("{}", fmt::join(out, ", "));
}

// Every input with its state, one line each.
std::string input_table(const msg::VerificationInputs& m) {
  std::string out;
  for (const auto& i : m.inputs())
    out += fmt::format("  {:<8} {:<12} {:<34} {}\n", i.ready() ? "ok" : "MISSING", i.name(),
                       i.source(), i.detail());
  return out;
}

// The verifier's inputs as they change (afford/verification/inputs); says when what it waits for
// changes.
struct InputWatch {
  std::mutex m;
  std::condition_variable cv;
  std::optional<msg::VerificationInputs> last;
  std::string said;
  void on(const msg::VerificationInputs& x) {
    std::lock_guard lock(m);
    last = x;
    const auto now = missing(x);
    if (now != said)
      fmt::print(stderr, "afford verify: {}\n",
                 now.empty() ? "afford-verify has all it needs" : "afford-verify waits for " + now);
    said = now;
    cv.notify_all();
  }
};

// Waits until afford-verify has every input (true), or wait_s have passed: then it prints each
// input with its state and returns false. A verifier that never says what it has is taken as
// ready once the wait is over.
bool inputs_ready(InputWatch& w, double wait_s, const std::atomic<bool>& stop) {
  std::unique_lock lock(w.m);
  const auto ready = [&] { return w.last && missing(*w.last).empty(); };
  if (wait_until(w.cv, lock, wait_s, stop, ready)) return true;
  if (stop) return false;
  if (!w.last) return true;
  fmt::print(stderr,
             "afford verify: afford-verify cannot try a hypothesis after {:.0f} s (--wait); what "
             "it needs:\n{}",
             wait_s, input_table(*w.last));
  return false;
}

int verify(const VerifyOptions& o, int domain, const std::atomic<bool>& stop) {
  Node node(cli_node_options(domain));
  std::mutex m;
  std::condition_variable cv;
  int got = 0;
  auto sub = node.subscribe<msg::VerificationResult>(
      "afford/verification/result",
      [&](const msg::VerificationResult& r) {
        std::lock_guard lock(m);
        ++got;
        fmt::print(
            "hypothesis {} ({} {}): {} ({}), peak {:.1f} N, displacement {:.1f} mm, contact {:.1f} "
            "N at ({:.3f}, "
            "{:.3f}, {:.3f}), {:.1f} s\n",
            r.hypothesis_id(), r.affordance(), r.end_effector(), r.decision(), r.reason(),
            r.peak_force_n(), r.displacement_m() * 1e3, r.contact_force_n(), r.p_W_contact().x(),
            r.p_W_contact().y(), r.p_W_contact().z(), r.duration_s());
        std::fflush(stdout);
        cv.notify_all();
      },
      Qos::events());
  InputWatch watch;
  auto inputs = node.subscribe<msg::VerificationInputs>(
      "afford/verification/inputs", [&](const msg::VerificationInputs& x) { watch.on(x); },
      Qos::state());
  auto pub = node.publish<msg::VerificationRequest>("afford/verification/request", Qos::events());
  if (!wait_for_reader(pub, o.wait_s, stop)) {
    fmt::print(stderr, "afford verify: no afford-verify on the domain within {:.0f} s\n", o.wait_s);
    return kExitUnavailable;
  }
  if (!inputs_ready(watch, o.wait_s, stop)) return kExitUnavailable;
  msg::VerificationRequest req;
  msg::stamp(req.header(), 1);
  req.hypothesis_ids(o.ids);
  pub.publish(req);
  // Without --count: as many results as ids asked for, or until the timeout / Ctrl-C for "all".
  const int want = o.count > 0 ? o.count : static_cast<int>(o.ids.size());
  std::unique_lock lock(m);
  if (!wait_until(cv, lock, o.timeout_s, stop, [&] { return want > 0 && got >= want; }) &&
      want > 0) {
    fmt::print(stderr, "afford verify: {} of {} results{}\n", got, want,
               stop ? "" : " before the timeout");
    return kExitFailure;
  }
  return kExitOk;
}

struct SendOptions {
  std::string event, to;
  std::vector<std::string> data;
  double wait_s = 5.0;
};

// Whether the statechart `name` runs (its last state, kept for late joiners, names it); else says
// which ones do.
bool statechart_there(Node& node, const std::string& name, double wait_s,
                      const std::atomic<bool>& stop) {
  std::mutex m;
  std::condition_variable cv;
  std::set<std::string> seen;
  auto sub = node.subscribe<msg::StatechartState>(
      "afford/statechart/state",
      [&](const msg::StatechartState& x) {
        std::lock_guard lock(m);
        seen.insert(x.statechart());
        cv.notify_all();
      },
      Qos::state());
  std::unique_lock lock(m);
  if (wait_until(cv, lock, wait_s, stop, [&] { return seen.count(name) > 0; })) return true;
  fmt::print(stderr, "afford statechart send: no statechart '{}' on the domain within {:.0f} s{}\n",
             name, wait_s,
             seen.empty() ? std::string(" (none runs)")
                          : fmt::format(" (running: {})", fmt::join(seen, ", ")));
  return false;
}

int send(const SendOptions& o, int domain, const std::atomic<bool>& stop) {
  msg::StatechartEvent e;
  msg::stamp(e.header(), 1);
  e.statechart(o.to);
  e.name(o.event);
  for (const auto& d : o.data) {
    const auto eq = d.find('=');
    if (eq == std::string::npos || eq == 0) {
      fmt::print(stderr, "afford statechart send: '{}': give name=value\n", d);
      return kExitUsage;
    }
    msg::EventDatum x;
    x.name(d.substr(0, eq));
    const auto text = d.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    x.is_text(text.empty() || !end || *end != '\0');
    if (x.is_text())
      x.text(text);
    else
      x.number(v);
    e.data().push_back(x);
  }
  Node node(cli_node_options(domain));
  if (!o.to.empty() && !statechart_there(node, o.to, o.wait_s, stop)) return kExitUnavailable;
  auto pub = node.publish<msg::StatechartEvent>("afford/statechart/events", Qos::events());
  if (!wait_for_reader(pub, o.wait_s, stop)) {
    fmt::print(stderr, "afford statechart send: no statechart on the domain within {:.0f} s\n",
               o.wait_s);
    return kExitFailure;
  }
  pub.publish(e);
  pub.flush(std::chrono::milliseconds(2000));  // reliable: it must arrive before we go
  fmt::print("sent '{}' to {} ({} listening)\n", o.event,
             o.to.empty() ? "every statechart" : "statechart '" + o.to + "'",
             pub.matched_subscriptions());
  return kExitOk;
}

}  // namespace

struct CheckOptions {
  std::string file;
  bool run = false;
};

// afford statechart check FILE [--run]: loads and validates a chart offline (no DDS); --run also
// enters it and runs it to stability with no host (every external send fails), so that an
// eventless loop shows here, not on the robot.
int check_chart(const CheckOptions& o) {
  std::shared_ptr<const statechart::Statechart> chart;
  try {
    chart = statechart::Statechart::load(o.file);
  } catch (const std::exception& e) {
    fmt::print(stderr, "afford statechart check: {}\n", e.what());
    return kExitConfig;
  }
  fmt::print("{}: statechart '{}', {} states\n", o.file, chart->name(), chart->states().size());
  if (!o.run) return kExitOk;
  statechart::Session session(chart);
  session.start(statechart::Session::Clock::now());
  if (!session.failure().empty()) {
    fmt::print(stderr, "afford statechart check: {}: {}\n", o.file, session.failure());
    return kExitFailure;
  }
  fmt::print("runs to stability in {}\n", fmt::join(session.active(), "/"));
  return kExitOk;
}

void add_verify_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain) {
  auto vo = std::make_shared<VerifyOptions>();
  auto* v = app.add_subcommand(
      "verify", "ask afford-verify to verify hypotheses by touch; print the results");
  v->add_option("ids", vo->ids,
                "hypothesis ids of the latest AffordanceHypotheses (none: every reachable "
                "lean/support hypothesis)");
  v->add_option("-n,--count", vo->count,
                "exit after N results (default: one per id; without ids: until Ctrl-C)");
  v->add_option("--wait", vo->wait_s,
                "seconds to wait for afford-verify and for what it needs (hypotheses, the robot "
                "state, a live wrench, the IK service); then it gives up, saying what is missing")
      ->check(kSeconds)
      ->capture_default_str();
  v->add_option("--timeout", vo->timeout_s, "seconds to wait for the results")
      ->check(kSeconds)
      ->capture_default_str();
  v->callback([vo, &rc, &stop, &domain] { rc = verify(*vo, domain, stop); });

  auto so = std::make_shared<SendOptions>();
  auto* sc = app.add_subcommand("statechart", "talk to running statecharts; check a chart");
  sc->require_subcommand(1);
  auto* s = sc->add_subcommand("send", "send an event (e.g. stop) to running statecharts");
  s->add_option("event", so->event, "event name, e.g. stop")->required();
  s->add_option("data", so->data, "event data: name=value (numbers where they parse)");
  s->add_option("--to", so->to, "the statechart instance (default: every one)");
  s->add_option("--wait", so->wait_s, "seconds to wait for a statechart")
      ->check(kSeconds)
      ->capture_default_str();
  s->callback([so, &rc, &stop, &domain] { rc = send(*so, domain, stop); });
  auto co = std::make_shared<CheckOptions>();
  auto* c = sc->add_subcommand("check", "load and validate an SCXML chart offline (no DDS)");
  c->add_option("file", co->file, "the SCXML file")->required();
  c->add_flag("--run", co->run, "also enter it and run it to stability (no host: sends fail)");
  c->callback([co, &rc] { rc = check_chart(*co); });
}

}  // namespace afford::cli
