#include "record_cmd.hpp"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/core/type_registry.hpp>
#include <afford/recorder/recorder.hpp>

#include "cli_node.hpp"
#include "guarded.hpp"

namespace afford::cli {

namespace {

using Clock = std::chrono::steady_clock;

// A recorder's reader keeps this many samples per topic for a burst the callback has not taken
// yet (a 1 kHz wrench for a second; the callback only copies into the recorder's queue).
constexpr int32_t kReaderDepth = 1000;
// How long one wait for new writers lasts: the stop conditions are checked this often.
constexpr auto kDiscoveryWait = std::chrono::milliseconds(200);
// A progress line this often (long recordings).
constexpr auto kProgressEvery = std::chrono::seconds(10);

struct RecordOptions {
  std::string out, folder;
  std::vector<std::string> topics;
  bool all = false;
  std::string exclude;
  double duration_s = 0;
  double max_size_mb = 0;
  std::string compression = "zstd";
};

// Where the recording goes without -o: a new afford_YYYYmmdd_HHMMSS.mcap (as rosbag2 names its
// bags) in --folder, else recording.mcap in the scenario's run folder (AFFORD_RUN_DIR: beside the
// logs), else a new file in the working folder.
std::string default_path(const std::string& folder) {
  const char* run_dir = std::getenv("AFFORD_RUN_DIR");
  if (folder.empty() && run_dir && *run_dir) return std::string(run_dir) + "/recording.mcap";
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "afford_%Y%m%d_%H%M%S.mcap", &tm);
  return folder.empty() ? std::string(buf) : folder + "/" + buf;
}

std::map<std::string, std::string> qos_metadata(const EndpointInfo& w) {
  return {{"type", w.type},
          {"reliability", w.reliability == Qos::Reliability::reliable ? "reliable" : "best_effort"},
          {"durability",
           w.durability == Qos::Durability::transient_local ? "transient_local" : "volatile"}};
}

// The topics being recorded: a channel and a DDS reader each.
class Session {
 public:
  Session(const RecordOptions& o, Node& node, recorder::Recorder& rec)
      : o_(o), node_(node), rec_(rec) {
    register_afford_msgs(registry_);
    if (!o.exclude.empty()) exclude_ = std::regex(o.exclude);
  }

  // Subscribes to every writer's topic that is chosen and not yet recorded; true if one was new.
  bool follow_writers() {
    bool added = false;
    for (const auto& e : node_.endpoints()) {
      if (!e.is_writer || readers_.count(e.topic) || !chosen(e.topic)) continue;
      const TypeSupport* type = registry_.find(e.type);
      if (!type) {
        if (warned_.insert(e.topic).second)
          fmt::print(stderr,
                     "afford record: '{}' is of type '{}', none of the project's: not recorded\n",
                     e.topic, e.type);
        continue;
      }
      const int channel = rec_.add_topic(
          {e.topic, std::string(type->name), std::string(type->idl), qos_metadata(e)});
      ReaderCallbacks cb;
      cb.on_cdr = [this, channel](const uint8_t* cdr, std::size_t n, const SampleInfo& i) {
        rec_.offer(channel, cdr, n, static_cast<uint64_t>(i.source_timestamp_ns),
                   static_cast<uint64_t>(i.reception_timestamp_ns));
      };
      readers_[e.topic] =
          node_.subscribe_any(e.topic, *type, std::move(cb), reader_qos_matching(e, kReaderDepth));
      fmt::print(stderr, "afford record: recording '{}' ({})\n", e.topic, e.type);
      added = true;
    }
    return added;
  }

  bool has_new_writer(const std::vector<EndpointInfo>& endpoints) const {
    for (const auto& e : endpoints)
      if (e.is_writer && !readers_.count(e.topic) && chosen(e.topic) && !warned_.count(e.topic))
        return true;
    return false;
  }

  void stop_reading() { readers_.clear(); }

 private:
  bool chosen(const std::string& topic) const {
    if (exclude_ && std::regex_search(topic, *exclude_)) return false;
    if (o_.all) return true;
    for (const auto& t : o_.topics)
      if (t == topic) return true;
    return false;
  }

  const RecordOptions& o_;
  Node& node_;
  recorder::Recorder& rec_;
  TypeRegistry registry_;
  std::optional<std::regex> exclude_;
  std::map<std::string, Subscription> readers_;
  std::set<std::string> warned_;
};

void print_counts(const recorder::Recorder& rec, const std::string& out) {
  uint64_t written = 0, dropped = 0;
  for (const auto& c : rec.counts()) {
    written += c.written;
    dropped += c.dropped;
    fmt::print("  {:<40} {:>9} received {:>9} written {:>7} dropped\n", c.topic, c.received,
               c.written, c.dropped);
  }
  fmt::print(
      "{}: {} messages, {:.1f} MB{}\n", out, written, rec.bytes_written() / 1e6,
      dropped ? fmt::format(", {} dropped (the disk was slower than the topics)", dropped) : "");
}

int record(const RecordOptions& o, const std::atomic<bool>& stop, int domain) {
  if (!o.all && o.topics.empty()) throw std::invalid_argument("record: name topics, or --all");
  recorder::RecorderOptions ro;
  if (!o.out.empty() && !o.folder.empty())
    throw std::invalid_argument("record: -o and --folder name the file twice: give one");
  if (!o.folder.empty()) std::filesystem::create_directories(o.folder);
  ro.path = o.out.empty() ? default_path(o.folder) : o.out;
  ro.max_file_bytes = static_cast<uint64_t>(o.max_size_mb * 1e6);
  ro.writer.compression =
      o.compression == "none" ? mcap::Compression::none : mcap::Compression::zstd;
  Node node(cli_node_options(domain));
  recorder::Recorder rec(ro);
  Session session(o, node, rec);
  const auto start = Clock::now();
  auto next_progress = start + kProgressEvery;
  fmt::print(stderr, "afford record: writing {} (Ctrl-C to stop)\n", ro.path);
  while (!stop && !rec.stopped_because()) {
    if (o.duration_s > 0 && Clock::now() - start >= std::chrono::duration<double>(o.duration_s))
      break;
    session.follow_writers();
    node.wait_for_endpoints([&](const auto& eps) { return stop || session.has_new_writer(eps); },
                            kDiscoveryWait);
    if (Clock::now() >= next_progress) {
      next_progress += kProgressEvery;
      fmt::print(stderr, "afford record: {:.1f} MB so far\n", rec.bytes_written() / 1e6);
    }
  }
  session.stop_reading();
  const auto why = rec.stopped_because();
  try {
    rec.stop();
  } catch (const mcap::McapError& e) {
    fmt::print(stderr, "afford record: {}\n", e.what());
  }
  print_counts(rec, ro.path);
  if (!why) return kExitOk;
  fmt::print(stderr, "afford record: stopped: {}\n", *why);
  return why->find("size limit") != std::string::npos ? kExitOk : kExitCantCreate;
}

}  // namespace

void add_record_command(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain) {
  auto o = std::make_shared<RecordOptions>();
  auto* r = app.add_subcommand("record", "record topics into an MCAP file (docs/recording.md)");
  r->add_option("topics", o->topics, "topics to record");
  r->add_option("-o,--output", o->out,
                "the file (default: $AFFORD_RUN_DIR/recording.mcap in a scenario, else "
                "afford_YYYYmmdd_HHMMSS.mcap)");
  r->add_option("--folder", o->folder, "a new afford_YYYYmmdd_HHMMSS.mcap in this folder");
  r->add_flag("--all", o->all, "every topic of a project type, also those that appear later");
  r->add_option("--exclude", o->exclude,
                "topics matching this regular expression are not recorded");
  r->add_option("--duration", o->duration_s, "stop after this many seconds")
      ->check(CLI::PositiveNumber);
  r->add_option("--max-size", o->max_size_mb, "stop when the file reaches this size (MB)")
      ->check(CLI::PositiveNumber);
  r->add_option(
       "--compression", o->compression,
       "of the chunks: zstd (level 1) or none (clouds of floats gain little, and cost CPU)")
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  r->callback([&rc, &stop, &domain, o] {
    rc = guarded<mcap::McapError, std::regex_error>("afford record",
                                                    [&] { return record(*o, stop, domain); });
  });
}

}  // namespace afford::cli
