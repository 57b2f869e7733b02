#include "play_cmd.hpp"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include <afford/core/cdr.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/core/type_registry.hpp>
#include <afford/mcap/mcap.hpp>

#include "cli_node.hpp"
#include "guarded.hpp"

namespace afford::cli {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// A replayed writer's history: a burst as deep as the recorder's reader keeps.
constexpr int32_t kWriterDepth = 1000;
// The pacing sleep is cut into slices this long, so Ctrl-C stops a slow replay at once.
constexpr auto kSleepSlice = 100ms;

struct PlayOptions {
  std::string file;
  double rate = 1.0;
  bool loop = false;
  double start_s = 0;
  std::vector<std::string> topics, remaps;
  double wait_s = 2.0;
};

// One recorded channel, replayed: its writer, the type's decoder and a sample to decode into.
struct Output {
  AnyPublisher pub;
  std::unique_ptr<CdrDecoder> decoder;
  std::shared_ptr<void> sample;
  uint64_t sent = 0, undecodable = 0;
};

Qos recorded_qos(const mcap::Channel& c) {
  Qos q = Qos::sensor(kWriterDepth);
  const auto at = [&](const char* key) {
    const auto it = c.metadata.find(key);
    return it == c.metadata.end() ? std::string() : it->second;
  };
  if (at("reliability") == "reliable") q.reliability = Qos::Reliability::reliable;
  if (at("durability") == "transient_local") q.durability = Qos::Durability::transient_local;
  return q;
}

std::map<std::string, std::string> parse_remaps(const std::vector<std::string>& remaps) {
  std::map<std::string, std::string> out;
  for (const auto& r : remaps) {
    const auto at = r.find(":=");
    if (at == std::string::npos || at == 0 || at + 2 == r.size())
      throw std::invalid_argument(fmt::format("--remap '{}': write FROM:=TO", r));
    out[r.substr(0, at)] = r.substr(at + 2);
  }
  return out;
}

class Player {
 public:
  Player(const PlayOptions& o, std::map<std::string, std::string> remaps, Node& node,
         const std::atomic<bool>& stop)
      : o_(o), node_(node), stop_(stop), remaps_(std::move(remaps)) {
    register_afford_msgs(registry_);
  }

  // The writer of a channel (made on its first message; nullptr: not replayed).
  Output* output_for(const mcap::Channel& c, const mcap::Schema* schema) {
    auto it = outputs_.find(c.id);
    if (it != outputs_.end()) return it->second.get();
    std::unique_ptr<Output> out;
    const TypeSupport* type = schema ? registry_.find(schema->name) : nullptr;
    if (chosen(c.topic) && type && c.message_encoding == "cdr") {
      out = std::make_unique<Output>();
      const std::string topic = remaps_.count(c.topic) ? remaps_.at(c.topic) : c.topic;
      out->pub = node_.publish_any(topic, *type, recorded_qos(c));
      out->decoder = std::make_unique<CdrDecoder>(*type);
      out->sample = type->make_sample();
      out->pub.wait_for_subscriptions(
          1, std::chrono::milliseconds(static_cast<int>(o_.wait_s * 1000)));
      fmt::print(stderr, "afford play: '{}' ({}) as '{}'\n", c.topic, type->name, topic);
    } else if (chosen(c.topic)) {
      fmt::print(stderr, "afford play: '{}' ({}) is of no project type: not replayed\n", c.topic,
                 schema ? schema->name : c.message_encoding);
    }
    return (outputs_[c.id] = std::move(out)).get();
  }

  // One pass over the file at the recorded timing; false when stopped.
  bool pass() {
    std::optional<uint64_t> t0;
    const auto wall0 = Clock::now();
    mcap::Reader reader(o_.file);
    bool stopped = false;
    reader.read_messages(
        [&](const mcap::Channel& c, const mcap::Schema* s, const mcap::Message& m) {
          if (stopped || stop_) return void(stopped = true);
          if (!t0) t0 = m.log_time_ns;
          const double since_s = 1e-9 * static_cast<double>(m.log_time_ns - *t0);
          if (since_s < o_.start_s) return;
          Output* out = output_for(c, s);
          if (!out) return;
          pace(wall0 + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>((since_s - o_.start_s) / o_.rate)));
          if (stop_) return void(stopped = true);
          const auto* bytes = reinterpret_cast<const uint8_t*>(m.data.data());
          if (!out->decoder->decode(bytes, m.data.size(), out->sample.get())) {
            ++out->undecodable;
            return;
          }
          out->pub.publish(out->sample.get());
          ++out->sent;
        });
    return !stopped;
  }

  void flush_and_report() {
    uint64_t sent = 0, bad = 0;
    for (auto& [id, out] : outputs_) {
      if (!out) continue;
      out->pub.flush(2s);  // reliable: delivered before we go
      sent += out->sent;
      bad += out->undecodable;
    }
    fmt::print("{}: {} messages replayed{}\n", o_.file, sent,
               bad ? fmt::format(", {} not decodable by their type (skipped)", bad) : "");
  }

 private:
  bool chosen(const std::string& topic) const {
    if (o_.topics.empty()) return true;
    for (const auto& t : o_.topics)
      if (t == topic) return true;
    return false;
  }
  // Waits until `when` (the recorded timing), in slices so that Ctrl-C ends it.
  void pace(Clock::time_point when) const {
    while (!stop_ && Clock::now() < when)
      std::this_thread::sleep_for(std::min<Clock::duration>(when - Clock::now(), kSleepSlice));
  }

  const PlayOptions& o_;
  Node& node_;
  const std::atomic<bool>& stop_;
  std::map<std::string, std::string> remaps_;
  TypeRegistry registry_;
  std::map<uint16_t, std::unique_ptr<Output>> outputs_;
};

int play(const PlayOptions& o, const std::atomic<bool>& stop, int domain) {
  // Bad arguments and a missing or foreign file fail before DDS starts.
  if (!(o.rate > 0)) throw std::invalid_argument("--rate must be > 0");
  auto remaps = parse_remaps(o.remaps);
  { mcap::Reader check(o.file); }
  Node node(cli_node_options(domain));
  Player player(o, std::move(remaps), node, stop);
  while (player.pass() && o.loop && !stop) {
  }
  player.flush_and_report();
  return kExitOk;
}

}  // namespace

void add_play_command(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain) {
  auto o = std::make_shared<PlayOptions>();
  auto* p = app.add_subcommand("play",
                               "republish a recording with its timing and QoS (docs/recording.md)");
  p->add_option("file", o->file, "MCAP file")->required();
  p->add_option("--rate", o->rate, "speed factor (2: twice as fast)")->capture_default_str();
  p->add_flag("--loop", o->loop, "start again at the end, until Ctrl-C");
  p->add_option("--start", o->start_s, "skip the first S seconds")->check(CLI::NonNegativeNumber);
  p->add_option("--topics", o->topics, "replay only these topics");
  p->add_option("--remap", o->remaps, "publish topic FROM as TO: FROM:=TO");
  p->add_option("--wait", o->wait_s, "at most this long for a subscriber of each topic first (s)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  p->callback([&rc, &stop, &domain, o] {
    rc = guarded<mcap::McapError>("afford play", [&] { return play(*o, stop, domain); });
  });
}

}  // namespace afford::cli
