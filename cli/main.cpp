// afford: the project's command-line tool. Subcommands: topic list|echo|hz, component list.
// Later issues add theirs (robot, reachability, perceive, ik, scenario) in their own files.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <afford/core/component.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/json_introspection.hpp>
#include <afford/core/monitor.hpp>
#include <afford/core/node.hpp>
#include <afford/core/rate_meter.hpp>
#include <afford/core/service.hpp>
#include <afford/core/signals.hpp>
#include <afford/core/type_registry.hpp>

#include "bag_cmd.hpp"
#include "cli_node.hpp"
#include "describe_cmd.hpp"
#include "doctor_cmd.hpp"
#include "ik_cmd.hpp"
#include "look_cmd.hpp"
#include "memory_cmd.hpp"
#include "param_cmd.hpp"
#include "perception_cmd.hpp"
#include "play_cmd.hpp"
#include "reachability_cmd.hpp"
#include "record_cmd.hpp"
#include "robot_cmd.hpp"
#include "scenario_cmd.hpp"
#include "snapshot_cmd.hpp"
#include "suggest.hpp"
#include "validators.hpp"
#include "verify_cmd.hpp"
#include "yaml_print.hpp"

namespace {

using namespace std::chrono_literals;
using afford::EndpointInfo;

std::atomic<bool> g_stop{false};

std::unique_ptr<afford::Node> make_node(int domain) {
  return std::make_unique<afford::Node>(afford::cli::cli_node_options(domain));
}

// Discovery has no end marker: like `ros2 topic list`, listen for the whole wait (an early exit on
// a quiet spell missed endpoints on a loaded machine), then report what was found.
std::vector<EndpointInfo> settle(afford::Node& node, std::chrono::milliseconds wait) {
  node.wait_for_endpoints([](const auto&) { return g_stop.load(); }, wait);
  return node.endpoints();
}

int topic_list(int domain, double wait_s, bool verbose) {
  auto node = make_node(domain);
  const auto eps = settle(*node, std::chrono::milliseconds(static_cast<int>(wait_s * 1000)));
  struct Row {
    std::set<std::string> types;
    int writers = 0, readers = 0;
  };
  std::map<std::string, Row> rows;
  for (const auto& e : eps) {
    auto& r = rows[e.topic];
    r.types.insert(e.type);
    (e.is_writer ? r.writers : r.readers)++;
  }
  if (rows.empty()) {
    std::fprintf(stderr, "no topics found on domain %d within %.1f s\n", node->domain_id(), wait_s);
    return afford::kExitOk;
  }
  for (const auto& [topic, r] : rows) {
    if (verbose) {
      std::cout << fmt::format("{}  [{}]  {} publisher(s), {} subscriber(s)\n", topic,
                               fmt::join(r.types, ", "), r.writers, r.readers);
    } else {
      std::cout << topic << "\n";
    }
  }
  return afford::kExitOk;
}

// Finds a writer of `topic` and returns it (its type and QoS decide the reader's).
std::optional<EndpointInfo> find_writer(afford::Node& node, const std::string& topic,
                                        double wait_s) {
  std::optional<EndpointInfo> found;
  node.wait_for_endpoints(
      [&](const std::vector<EndpointInfo>& eps) {
        for (const auto& e : eps) {
          if (e.is_writer && e.topic == topic) {
            found = e;
            return true;
          }
        }
        return g_stop.load();
      },
      std::chrono::milliseconds(static_cast<int>(wait_s * 1000)));
  return found;
}

struct Subscribed {
  std::unique_ptr<afford::Node> node;
  const afford::TypeSupport* type = nullptr;
  afford::Subscription sub;
};

int open_topic(Subscribed& s, int domain, const std::string& topic, double wait_s,
               const afford::TypeRegistry& registry, afford::ReaderCallbacks cb) {
  s.node = make_node(domain);
  const auto w = find_writer(*s.node, topic, wait_s);
  if (!w) {
    std::fprintf(stderr, "no publisher of topic '%s' on domain %d within %.1f s\n", topic.c_str(),
                 s.node->domain_id(), wait_s);
    return afford::kExitUnavailable;
  }
  s.type = registry.find(w->type);
  if (s.type == nullptr) {
    std::fprintf(stderr, "topic '%s' has type '%s', which is not one of the project's types\n",
                 topic.c_str(), w->type.c_str());
    return afford::kExitUnavailable;
  }
  s.sub = s.node->subscribe_any(topic, *s.type, std::move(cb), afford::reader_qos_matching(*w));
  return afford::kExitOk;
}

// Elements of a sequence `topic echo` shows without --full (YAML) or --truncate: a cloud has
// millions; ros2 topic echo cuts at 128.
constexpr std::size_t kEchoHead = 16;

int topic_echo(int domain, const std::string& topic, int count, bool json, bool full, int truncate,
               double wait_s, const afford::TypeRegistry& registry) {
  std::mutex mutex;
  std::condition_variable cv;
  int printed = 0;
  // YAML cuts long sequences unless --full; JSON keeps the whole schema unless --truncate N.
  const afford::JsonOptions jo{truncate >= 0  ? static_cast<std::size_t>(truncate)
                               : json || full ? 0u
                                              : kEchoHead};
  afford::ReaderCallbacks cb;
  Subscribed s;
  cb.on_sample = [&](const void* sample, const afford::SampleInfo&) {
    nlohmann::ordered_json j;
    s.type->to_json(j, sample, jo);
    std::lock_guard lock(mutex);
    if (count > 0 && printed >= count) return;
    if (json) {
      std::cout << j.dump() << "\n";
    } else {
      afford::cli::print_yaml(std::cout, j);
      std::cout << "---\n";
    }
    std::cout.flush();
    ++printed;
    cv.notify_all();
  };
  if (int rc = open_topic(s, domain, topic, wait_s, registry, std::move(cb)); rc != 0) return rc;
  std::unique_lock lock(mutex);
  while (!g_stop && (count <= 0 || printed < count)) cv.wait_for(lock, 100ms);
  lock.unlock();
  s.sub.reset();
  return afford::kExitOk;
}

// The project's type named `name` (afford::msg::Primitives), written with slashes
// (afford/msg/Primitives) or by its last part (Primitives); nullptr when none or several match.
const afford::TypeSupport* find_type(const afford::TypeRegistry& registry, std::string name) {
  for (std::size_t at; (at = name.find('/')) != std::string::npos;) name.replace(at, 1, "::");
  if (const auto* t = registry.find(name)) return t;
  const afford::TypeSupport* found = nullptr;
  for (const auto& n : registry.names()) {
    if (n.size() <= name.size() + 2 || n.compare(n.size() - name.size(), name.size(), name) != 0 ||
        n.compare(n.size() - name.size() - 2, 2, "::") != 0)
      continue;
    if (found) return nullptr;  // ambiguous
    found = registry.find(n);
  }
  return found;
}

struct PubArgs {
  std::string topic, type, data = "{}";
  double rate_hz = 1.0;
  int count = 1;
  double wait_s = 2.0;
};

// `afford topic pub`: a sample of any project type from YAML/JSON, --count times at --rate (0:
// until Ctrl-C), once a subscriber is there (at most --wait).
int topic_pub(int domain, const PubArgs& a, const afford::TypeRegistry& registry) {
  const auto* type = find_type(registry, a.type);
  if (type == nullptr) {
    std::fprintf(stderr,
                 "afford topic pub: '%s' names none (or several) of the project's types: %s\n",
                 a.type.c_str(), fmt::format("{}", fmt::join(registry.names(), ", ")).c_str());
    return afford::kExitUsage;
  }
  auto sample = type->make_sample();
  try {
    type->from_json(afford::cli::json_from_yaml(a.data), sample.get());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "afford topic pub: %s: %s\n", std::string(type->name).c_str(), e.what());
    return afford::kExitUsage;
  }
  auto node = make_node(domain);
  // Reliable and transient local: it matches every reader's QoS, and a late one still gets the
  // last.
  auto pub = node->publish_any(a.topic, *type, afford::Qos::state());
  pub.wait_for_subscriptions(1, std::chrono::milliseconds(static_cast<int>(a.wait_s * 1000)));
  const auto period = std::chrono::duration<double>(1.0 / a.rate_hz);
  auto next = std::chrono::steady_clock::now();
  int sent = 0;
  for (; !g_stop && (a.count == 0 || sent < a.count); ++sent) {
    while (!g_stop && std::chrono::steady_clock::now() < next)
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              next - std::chrono::steady_clock::now()),
          100ms));  // the rate's pacing, not synchronisation
    if (g_stop) break;
    pub.publish(sample.get());
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
  }
  pub.flush(2s);  // reliable: delivered before we go
  std::printf("published %d %s on %s (%zu subscriber(s))\n", sent, std::string(type->name).c_str(),
              a.topic.c_str(), pub.matched_subscriptions());
  return afford::kExitOk;
}

struct CallArgs {
  std::string service, data = "{}";
  double wait_s = 5.0, timeout_s = 60.0;
  bool json = false;
};

// The server's request reader and reply writer of a service, once discovered (their types are
// the request's and the reply's).
struct ServiceEnds {
  const afford::TypeSupport *request = nullptr, *reply = nullptr;
};
ServiceEnds find_service(afford::Node& node, const std::string& name, double wait_s,
                         const afford::TypeRegistry& registry) {
  ServiceEnds ends;
  node.wait_for_endpoints(
      [&](const std::vector<EndpointInfo>& eps) {
        for (const auto& e : eps) {
          if (!e.is_writer && e.topic == afford::service_request_topic(name))
            ends.request = registry.find(e.type);
          if (e.is_writer && e.topic == afford::service_reply_topic(name))
            ends.reply = registry.find(e.type);
        }
        return (ends.request && ends.reply) || g_stop.load();
      },
      std::chrono::milliseconds(static_cast<int>(wait_s * 1000)));
  return ends;
}

// The reply's JSON once it comes for this client (its reply reader's GUID) and request 1.
struct ReplyInbox {
  std::mutex m;
  std::condition_variable cv;
  std::optional<nlohmann::ordered_json> reply;
};

// `afford service call NAME 'YAML'`: the request of any project service from YAML/JSON (its
// rpc header filled here), the reply printed; exit 0 on REPLY_OK, 64 on a bad request, 69 without
// a server, 1 on a server error or no reply within --timeout.
int service_call(int domain, const CallArgs& a, const afford::TypeRegistry& registry) {
  auto node = make_node(domain);
  const auto ends = find_service(*node, a.service, a.wait_s, registry);
  if (!ends.request || !ends.reply) {
    std::fprintf(stderr, "afford service call: no server of '%s' on domain %d within %.1f s\n",
                 a.service.c_str(), node->domain_id(), a.wait_s);
    return afford::kExitUnavailable;
  }
  ReplyInbox inbox;
  afford::ReaderCallbacks cb;
  nlohmann::ordered_json me;
  cb.on_sample = [&](const void* sample, const afford::SampleInfo&) {
    nlohmann::ordered_json j;
    ends.reply->to_json(j, sample, afford::JsonOptions{0});
    std::lock_guard lock(inbox.m);
    if (j["rpc"]["client_id"] != me || j["rpc"]["request_id"] != 1) return;  // another client's
    inbox.reply = std::move(j);
    inbox.cv.notify_all();
  };
  auto replies = node->subscribe_any(afford::service_reply_topic(a.service), *ends.reply,
                                     std::move(cb), afford::Qos::events());
  {
    std::lock_guard lock(inbox.m);
    for (const auto b : replies.guid()) me.push_back(b);
  }
  auto request = ends.request->make_sample();
  try {
    ends.request->from_json(afford::cli::json_from_yaml(a.data), request.get());
    ends.request->from_json({{"rpc", {{"client_id", me}, {"request_id", 1}}}}, request.get());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "afford service call: %s: %s\n", std::string(ends.request->name).c_str(),
                 e.what());
    return afford::kExitUsage;
  }
  auto requests = node->publish_any(afford::service_request_topic(a.service), *ends.request,
                                    afford::Qos::events());
  const auto wait = std::chrono::milliseconds(static_cast<int>(a.wait_s * 1000));
  // The server answers only a client whose reply reader its writer has matched.
  if (!requests.wait_for_subscriptions(1, wait) || !replies.wait_for_publications(1, wait)) {
    std::fprintf(stderr, "afford service call: the server of '%s' did not match within %.1f s\n",
                 a.service.c_str(), a.wait_s);
    return afford::kExitUnavailable;
  }
  requests.publish(request.get());
  std::unique_lock lock(inbox.m);
  if (!afford::cli::wait_until(inbox.cv, lock, a.timeout_s, g_stop,
                               [&] { return inbox.reply.has_value(); })) {
    std::fprintf(stderr, "afford service call: no reply from '%s' within %.1f s\n",
                 a.service.c_str(), a.timeout_s);
    return afford::kExitFailure;
  }
  if (a.json)
    std::cout << inbox.reply->dump() << "\n";
  else
    afford::cli::print_yaml(std::cout, *inbox.reply);
  const auto status = (*inbox.reply)["rpc"]["status"];
  if (status == "REPLY_OK") return afford::kExitOk;
  std::fprintf(stderr, "afford service call: %s: %s\n", status.get<std::string>().c_str(),
               (*inbox.reply)["rpc"]["error_message"].get<std::string>().c_str());
  return status == "REPLY_BAD_REQUEST" ? afford::kExitUsage : afford::kExitFailure;
}

int topic_hz(int domain, const std::string& topic, double duration_s, std::size_t window,
             double wait_s, const afford::TypeRegistry& registry) {
  std::mutex mutex;
  afford::RateMeter meter(window);
  uint64_t total = 0;
  afford::ReaderCallbacks cb;
  cb.on_sample = [&](const void*, const afford::SampleInfo&) {
    std::lock_guard lock(mutex);
    meter.add(std::chrono::steady_clock::now().time_since_epoch().count());
    ++total;
  };
  Subscribed s;
  if (int rc = open_topic(s, domain, topic, wait_s, registry, std::move(cb)); rc != 0) return rc;
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop) {
    std::this_thread::sleep_for(1s);  // a report period, not synchronisation
    std::lock_guard lock(mutex);
    const auto st = meter.stats();
    if (st.samples < 2) {
      std::cout << "no new samples\n";
    } else {
      std::cout << fmt::format(
          "average rate: {:.3f} Hz\n\tmin: {:.4f} s  max: {:.4f} s  std dev: {:.5f} s  window: "
          "{}\n",
          st.rate_hz, st.min_period_s, st.max_period_s, st.stddev_period_s, st.samples);
    }
    std::cout.flush();
    if (duration_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
            duration_s) {
      break;
    }
  }
  return afford::kExitOk;
}

int component_list(int domain, double wait_s, bool json, bool watch) {
  auto node = make_node(domain);
  const auto print_entry = [&](const afford::ComponentMonitor::Entry& e) {
    const auto& s = e.status;
    if (json) {
      nlohmann::ordered_json j{{"name", s.name()},
                               {"kind", s.kind()},
                               {"host", s.host()},
                               {"pid", s.pid()},
                               {"state", afford::to_string(s.state())},
                               {"liveness", afford::to_string(e.liveness)},
                               {"uptime_s", s.uptime_s()},
                               {"last_error", s.last_error()}};
      std::cout << j.dump() << "\n";
    } else {
      std::cout << fmt::format("{:<28} {:<28} {:<14} {:>7} {:<13} {:<8} {:>9.1f}  {}\n", s.name(),
                               s.kind(), s.host(), s.pid(), afford::to_string(s.state()),
                               afford::to_string(e.liveness), s.uptime_s(), s.last_error());
    }
  };
  const auto header = [&] {
    if (!json) {
      std::cout << fmt::format("{:<28} {:<28} {:<14} {:>7} {:<13} {:<8} {:>9}  {}\n", "NAME",
                               "KIND", "HOST", "PID", "STATE", "LIVENESS", "UPTIME_S",
                               "LAST_ERROR");
    }
  };
  if (watch) {
    header();
    std::mutex m;
    afford::ComponentMonitor mon(*node, [&](const afford::ComponentMonitor::Entry& e) {
      std::lock_guard lock(m);
      print_entry(e);
      std::cout.flush();
    });
    while (!g_stop) std::this_thread::sleep_for(100ms);  // until Ctrl-C
    return afford::kExitOk;
  }
  afford::ComponentMonitor mon(*node);
  const auto census =
      afford::take_census(*node, mon, std::chrono::milliseconds(static_cast<int>(wait_s * 1000)),
                          [] { return g_stop.load(); });
  const auto& entries = census.entries;
  const std::string joining =
      census.joining.empty() ? std::string()
                             : fmt::format("({} more may still be joining: {})\n",
                                           census.joining.size(), fmt::join(census.joining, ", "));
  if (entries.empty()) {
    std::fprintf(stderr, "no components found on domain %d within %.1f s\n%s", node->domain_id(),
                 wait_s, joining.c_str());
    return afford::kExitOk;
  }
  header();
  for (const auto& e : entries) print_entry(e);
  std::fputs(joining.c_str(), stderr);
  return afford::kExitOk;
}

}  // namespace

namespace {

// The options of the DDS inspection commands (topic list/echo/hz, component list).
struct DdsArgs {
  int domain = -1;
  double wait_s = 2.0, echo_wait_s = 5.0, duration_s = 0, comp_wait_s = 5.0;
  bool verbose = false, json = false, full = false, watch = false;
  std::string topic_name;
  int count = 0, truncate = -1;
  std::size_t window = 10000;
  PubArgs pub;
  CallArgs call;
  CLI::App *list = nullptr, *echo = nullptr, *hz = nullptr, *clist = nullptr, *pubc = nullptr,
           *callc = nullptr;
};

void add_topic_commands(CLI::App& app, DdsArgs& a) {
  auto* topic = app.add_subcommand("topic", "inspect DDS topics");
  topic->require_subcommand(1);
  a.list = topic->add_subcommand("list", "list the topics on the domain");
  a.list->add_option("--wait", a.wait_s, "seconds to wait for discovery")
      ->check(afford::cli::kSeconds)
      ->capture_default_str();
  a.list->add_flag("-v,--verbose", a.verbose, "show types and endpoint counts");
  a.echo = topic->add_subcommand("echo", "print the samples of a topic");
  a.echo->add_option("topic", a.topic_name, "topic name")->required();
  a.echo->add_option("-n,--count", a.count, "exit after N samples (0: until Ctrl-C)");
  a.echo->add_flag("--json", a.json, "one JSON object per line, every sequence whole");
  a.echo->add_flag("--full", a.full, "print long sequences whole (default: first 16 elements)");
  a.echo
      ->add_option("--truncate", a.truncate,
                   "show the first N elements of each sequence ({\"size\": M, \"head\": [...]} "
                   "in JSON)")
      ->check(CLI::Range(0, 1 << 30));
  a.echo->add_option("--wait", a.echo_wait_s, "seconds to wait for a publisher")
      ->check(afford::cli::kSeconds)
      ->capture_default_str();
  a.pubc = topic->add_subcommand("pub", "publish a sample of any project type, from YAML or JSON");
  a.pubc->add_option("topic", a.pub.topic, "topic name")->required();
  a.pubc
      ->add_option("type", a.pub.type,
                   "type: afford::msg::Primitives, afford/msg/Primitives or Primitives")
      ->required();
  a.pubc
      ->add_option("data", a.pub.data,
                   "the sample in YAML or JSON, e.g. '{up: {z: 1}, primitives: [{id: 3}]}' "
                   "(members left out keep their defaults)")
      ->capture_default_str();
  a.pubc->add_option("-r,--rate", a.pub.rate_hz, "samples per second")
      ->check(CLI::Range(1e-3, 1e4))
      ->capture_default_str();
  a.pubc->add_option("-n,--count", a.pub.count, "samples to send (0: until Ctrl-C)")
      ->check(CLI::Range(0, 1 << 30))
      ->capture_default_str();
  a.pubc->add_option("--wait", a.pub.wait_s, "at most this long for a subscriber first (s)")
      ->check(afford::cli::kSeconds)
      ->capture_default_str();
  a.hz = topic->add_subcommand("hz", "measure the publication rate of a topic");
  a.hz->add_option("topic", a.topic_name, "topic name")->required();
  a.hz->add_option("--duration", a.duration_s, "exit after this many seconds (0: until Ctrl-C)");
  a.hz->add_option("-w,--window", a.window, "samples in the statistics window")
      ->check(afford::cli::kCount)
      ->capture_default_str();
  a.hz->add_option("--wait", a.echo_wait_s, "seconds to wait for a publisher")
      ->check(afford::cli::kSeconds)
      ->capture_default_str();
}

void add_service_commands(CLI::App& app, DdsArgs& a) {
  auto* svc = app.add_subcommand("service", "call the project's services");
  svc->require_subcommand(1);
  a.callc = svc->add_subcommand("call",
                                "call a service (afford/ik/solve, ...) with a request in "
                                "YAML or JSON; print the reply");
  a.callc->add_option("name", a.call.service, "service name, e.g. afford/ik/solve")->required();
  a.callc
      ->add_option("request", a.call.data,
                   "the request without its rpc header (members left out keep their defaults)")
      ->capture_default_str();
  a.callc->add_option("--wait", a.call.wait_s, "at most this long for the server (s)")
      ->check(afford::cli::kSeconds)
      ->capture_default_str();
  a.callc->add_option("--timeout", a.call.timeout_s, "at most this long for the reply (s)")
      ->check(afford::cli::kSeconds)
      ->capture_default_str();
  a.callc->add_flag("--json", a.call.json, "the reply as one JSON object");
}

void add_component_commands(CLI::App& app, DdsArgs& a, int& rc) {
  auto* comp = app.add_subcommand("component", "inspect running components");
  comp->require_subcommand(1);
  afford::cli::add_describe_command(*comp, rc, g_stop, a.domain);
  a.clist = comp->add_subcommand("list", "list components from their heartbeats");
  a.clist
      ->add_option("--wait", a.comp_wait_s,
                   "at most this many seconds for discovery to settle (it ends earlier once "
                   "every participant's heartbeat has come)")
      ->check(afford::cli::kSeconds)
      ->capture_default_str();
  a.clist->add_flag("--json", a.json, "one JSON object per line");
  a.clist->add_flag("--watch", a.watch, "print every change until Ctrl-C");
}

int run_dds_command(const DdsArgs& a, const afford::TypeRegistry& registry) {
  try {
    if (*a.list) return topic_list(a.domain, a.wait_s, a.verbose);
    if (*a.echo)
      return topic_echo(a.domain, a.topic_name, a.count, a.json, a.full, a.truncate, a.echo_wait_s,
                        registry);
    if (*a.pubc) return topic_pub(a.domain, a.pub, registry);
    if (*a.callc) return service_call(a.domain, a.call, registry);
    if (*a.hz)
      return topic_hz(a.domain, a.topic_name, a.duration_s, a.window, a.echo_wait_s, registry);
    if (*a.clist) return component_list(a.domain, a.comp_wait_s, a.json, a.watch);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "afford: %s\n", e.what());
    return afford::kExitConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "afford: %s\n", e.what());
    return afford::kExitUnavailable;
  }
  return afford::kExitUsage;
}

// The components next to this tool, and where the docs are (afford --help's last lines).
std::string help_footer() {
  std::vector<std::string> components;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(afford::cli::own_bin_dir(), ec)) {
    const auto name = e.path().filename().string();
    if (name.rfind("afford-", 0) == 0 && ::access(e.path().c_str(), X_OK) == 0)
      components.push_back(name);
  }
  std::sort(components.begin(), components.end());
  return fmt::format(
      "\nComponents (each a process; `NAME --help` lists its parameters):\n  {}\n\n"
      "Docs: docs/ of the source tree, or {} once installed (README.md, docs/architecture.md "
      "first).",
      components.empty() ? std::string("(none found next to this tool)")
                         : fmt::format("{}", fmt::join(components, " ")),
      AFFORD_DOC_DIR);
}

// "did you mean 'topic list'?" for the first word that names no subcommand where one is expected
// ("" when there is none, or nothing near it).
std::string suggestion(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-' || word.find_first_not_of("0123456789.") == word.npos)
      continue;  // an option, or an option's number
    std::vector<std::string> names;
    for (const auto* sub : at->get_subcommands({})) names.push_back(sub->get_name());
    if (names.empty()) return "";  // a leaf command's argument
    if (std::find(names.begin(), names.end(), word) != names.end()) {
      at = at->get_subcommand(word);
      path += word + " ";
      continue;
    }
    const auto near = afford::cli::nearest(word, names);
    if (near.empty())
      return fmt::format("'{}' is no command of 'afford {}'; it has: {}", word, path,
                         fmt::join(names, ", "));
    return fmt::format("'{}' is no command; did you mean 'afford {}{}'?", word, path, near[0]);
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  afford::StopSignals signals([](int) { g_stop = true; });
  afford::TypeRegistry registry;
  afford::register_afford_msgs(registry);

  CLI::App app{"afford: whole-body affordance framework tool"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("afford ") + AFFORD_VERSION);
  DdsArgs dds;
  app.add_option("--domain", dds.domain, "DDS domain id (default: AFFORD_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  int rc = afford::kExitUsage;
  add_topic_commands(app, dds);
  add_component_commands(app, dds, rc);
  afford::cli::add_param_commands(app, rc, g_stop, dds.domain);
  add_service_commands(app, dds);
  afford::cli::add_robot_commands(app, rc);
  afford::cli::add_look_command(app, rc, g_stop, dds.domain);
  afford::cli::add_reachability_commands(app, rc, g_stop);
  afford::cli::add_perception_commands(app, rc);
  afford::cli::add_ik_commands(app, rc);
  afford::cli::add_verify_commands(app, rc, g_stop, dds.domain);
  afford::cli::add_memory_commands(app, rc, g_stop, dds.domain);
  afford::cli::add_scenario_commands(app, rc, g_stop, afford::cli::own_bin_dir());
  afford::cli::add_bag_commands(app, rc);
  afford::cli::add_record_command(app, rc, g_stop, dds.domain);
  afford::cli::add_play_command(app, rc, g_stop, dds.domain);
  afford::cli::add_doctor_command(app, rc);
  afford::cli::add_snapshot_command(app, rc, g_stop, afford::cli::own_bin_dir());
  app.footer(help_footer());

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    if (code != 0)
      if (const auto hint = suggestion(app, argc, argv); !hint.empty())
        std::fprintf(stderr, "afford: %s\n", hint.c_str());
    return code == 0 ? afford::kExitOk : afford::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "afford: %s\n", e.what());
    return afford::kExitFailure;
  }
  if (app.got_subcommand("robot") || app.got_subcommand("reachability") ||
      app.got_subcommand("perceive") || app.got_subcommand("sim") || app.got_subcommand("ik") ||
      app.got_subcommand("verify") || app.got_subcommand("statechart") ||
      app.got_subcommand("memory") || app.got_subcommand("scenario") ||
      app.got_subcommand("doctor") || app.got_subcommand("param") ||
      app.got_subcommand("snapshot") || app.got_subcommand("bag") || app.got_subcommand("record") ||
      app.got_subcommand("play") ||
      (app.got_subcommand("component") &&
       app.get_subcommand("component")->got_subcommand("describe"))) {
    return rc;
  }
  return run_dds_command(dds, registry);
}
