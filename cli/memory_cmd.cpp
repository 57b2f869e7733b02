// afford memory list [--json]: the belief of afford-memory (transient local: the last one comes at
// once to a new reader), printed as tables or as the whole message in JSON.
#include "memory_cmd.hpp"

#include <condition_variable>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/msg/memory_traits.hpp>
#include <afford/msg/time.hpp>

#include "cli_node.hpp"
#include "validators.hpp"

namespace afford::cli {
namespace {

struct ListOptions {
  bool json = false;
  double wait_s = 5.0;
  std::string topic = "afford/memory/belief";
};

const char* type_name(msg::PrimitiveType t) {
  return t == msg::PRIMITIVE_PLANE ? "plane" : "cylinder";
}

void print_surfaces(const msg::Belief& b, int64_t now_ns) {
  fmt::print("surfaces (world frame):\n  {:>4}  {:<8}  {:>22}  {:>13}  {:>5}  {:>6}  {:>9}\n", "id",
             "type", "centre (m)", "size (m)", "seen", "misses", "last (s)");
  for (const auto& e : b.primitives()) {
    const auto& p = e.primitive();
    const auto& c = p.pose().position();
    const std::string size = p.type() == msg::PRIMITIVE_PLANE
                                 ? fmt::format("{:.2f} x {:.2f}", p.extent().x(), p.extent().y())
                                 : fmt::format("r {:.3f} l {:.2f}", p.radius(), p.length());
    fmt::print("  {:>4}  {:<8}  {:>22}  {:>13}  {:>5}  {:>6}  {:>9.1f}\n", e.id(),
               type_name(p.type()), fmt::format("({:.2f}, {:.2f}, {:.2f})", c.x(), c.y(), c.z()),
               size, e.observations(), e.misses(), (now_ns - msg::to_ns(e.last_seen())) * 1e-9);
  }
}

void print_hypotheses(const msg::Belief& b) {
  fmt::print("hypotheses:\n  {:>4}  {:>4}  {:<8}  {:<12}  {:>9}  {:>9}  {:<10}  {}\n", "id", "surf",
             "affords", "end effector", "reachable", "stability", "state", "last try");
  for (const auto& e : b.hypotheses()) {
    const auto& h = e.hypothesis();
    const std::string last =
        e.tries() == 0 ? "-"
                       : fmt::format("{} ({}, {:.1f} N, {:.1f} mm; {} tries)", e.last_decision(),
                                     e.last_reason(), e.last_peak_force_n(),
                                     e.last_displacement_m() * 1e3, e.tries());
    fmt::print("  {:>4}  {:>4}  {:<8}  {:<12}  {:>9}  {:>9.2f}  {:<10}  {}\n", e.id(),
               e.primitive_id(), h.affordance(), h.end_effector(), h.reachable() ? "yes" : "no",
               h.best_stability(), e.verification(), last);
  }
}

int list(const ListOptions& o, int domain, const std::atomic<bool>& stop) {
  Node node(cli_node_options(domain));
  std::mutex m;
  std::condition_variable cv;
  std::optional<msg::Belief> belief;
  auto sub = node.subscribe<msg::Belief>(
      o.topic,
      [&](const msg::Belief& b) {
        std::lock_guard lock(m);
        belief = b;
        cv.notify_all();
      },
      Qos::state());
  {
    std::unique_lock lock(m);
    wait_until(cv, lock, o.wait_s, stop, [&] { return belief.has_value(); });
  }
  std::lock_guard lock(m);
  if (!belief) {
    fmt::print(stderr,
               "afford memory list: no belief on '{}' within {:.0f} s (is afford-memory "
               "running on this domain?)\n",
               o.topic, o.wait_s);
    return kExitFailure;
  }
  if (o.json) {
    nlohmann::ordered_json j;
    MessageTraits<msg::Belief>::support().to_json(j, &*belief, JsonOptions{0});
    fmt::print("{}\n", j.dump(2));
    return kExitOk;
  }
  fmt::print("belief: {} surfaces, {} hypotheses; {} frames fused, {} verification results\n",
             belief->primitives().size(), belief->hypotheses().size(), belief->frames(),
             belief->results());
  const int64_t now = msg::realtime_ns();
  print_surfaces(*belief, now);
  print_hypotheses(*belief);
  return kExitOk;
}

}  // namespace

void add_memory_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain) {
  auto* mem = app.add_subcommand("memory", "what afford-memory believes");
  mem->require_subcommand(1);
  auto lo = std::make_shared<ListOptions>();
  auto* l = mem->add_subcommand("list", "print the belief: surfaces and hypotheses with states");
  l->add_flag("--json", lo->json, "the whole Belief message as JSON");
  l->add_option("--wait", lo->wait_s, "seconds to wait for the belief")
      ->check(kSeconds)
      ->capture_default_str();
  l->add_option("--topic", lo->topic, "the belief topic")->capture_default_str();
  l->callback([lo, &rc, &stop, &domain] { rc = list(*lo, domain, stop); });
}

}  // namespace afford::cli
