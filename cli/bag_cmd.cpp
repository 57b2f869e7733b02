#include "bag_cmd.hpp"

#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/core/cdr.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/type_registry.hpp>
#include <afford/mcap/mcap.hpp>

#include "guarded.hpp"

namespace afford::cli {

namespace {

namespace mcap = afford::mcap;

struct BagInfo {
  mcap::Summary summary;
  uint64_t bytes = 0;
  std::string damage;  // why the file could not be read to its end ("" when whole)
};

// The summary from the file's index, or by scanning it (an unfinished recording), up to where it
// stops when it is cut short or corrupt.
BagInfo read_info(const std::string& file) {
  BagInfo info;
  mcap::Reader reader(file);
  info.bytes = reader.file_size();
  if (auto s = reader.summary()) {
    info.summary = std::move(*s);
    return info;
  }
  info.summary = reader.scan(&info.damage);
  return info;
}

double duration_s(const mcap::Statistics& st) {
  return st.message_count
             ? 1e-9 * static_cast<double>(st.message_end_time_ns - st.message_start_time_ns)
             : 0.0;
}

nlohmann::ordered_json to_json(const std::string& file, const BagInfo& info) {
  const auto& st = info.summary.statistics;
  nlohmann::ordered_json j{{"file", file},
                           {"bytes", info.bytes},
                           {"indexed", info.summary.from_index},
                           {"messages", st.message_count},
                           {"chunks", st.chunk_count},
                           {"start_ns", st.message_start_time_ns},
                           {"end_ns", st.message_end_time_ns},
                           {"duration_s", duration_s(st)},
                           {"channels", nlohmann::ordered_json::array()}};
  for (const auto& [id, c] : info.summary.channels) {
    const auto sc = info.summary.schemas.find(c.schema_id);
    const auto n = st.channel_message_counts.count(id) ? st.channel_message_counts.at(id) : 0;
    j["channels"].push_back({{"id", id},
                             {"topic", c.topic},
                             {"type", sc == info.summary.schemas.end() ? "" : sc->second.name},
                             {"encoding", c.message_encoding},
                             {"messages", n},
                             {"rate_hz", duration_s(st) > 0 ? n / duration_s(st) : 0.0},
                             {"metadata", c.metadata}});
  }
  if (!info.damage.empty()) j["damage"] = info.damage;
  return j;
}

void print_human(const nlohmann::ordered_json& j) {
  fmt::print("{}: {:.1f} MB, {} messages in {} chunks over {:.3f} s{}\n",
             j["file"].get<std::string>(), j["bytes"].get<double>() / 1e6,
             j["messages"].get<uint64_t>(), j["chunks"].get<uint64_t>(),
             j["duration_s"].get<double>(), j["indexed"].get<bool>() ? "" : " (no index: scanned)");
  for (const auto& c : j["channels"]) {
    fmt::print("  {:<40} {:<36} {:>8} msgs  {:>8.1f} Hz  {}\n", c["topic"].get<std::string>(),
               c["type"].get<std::string>(), c["messages"].get<uint64_t>(),
               c["rate_hz"].get<double>(), c["encoding"].get<std::string>());
  }
}

int info(const std::string& file, bool json) {
  const BagInfo bag = read_info(file);
  const auto j = to_json(file, bag);
  if (json)
    std::cout << j.dump() << "\n";
  else
    print_human(j);
  if (bag.damage.empty()) return kExitOk;
  fmt::print(stderr,
             "afford bag info: {}\n  read up to there; `afford bag recover {}` rewrites it whole\n",
             bag.damage, file);
  return kExitConfig;
}

int recover(const std::string& in, std::string out) {
  if (out.empty()) {
    const auto dot = in.rfind(".mcap");
    out = (dot == std::string::npos ? in : in.substr(0, dot)) + ".recovered.mcap";
  }
  if (out == in) throw std::invalid_argument("recover: -o must name another file than the input");
  const mcap::RecoverReport r = mcap::recover(in, out);
  fmt::print("{}: {} messages from {} complete chunks ({} of {} bytes){}\n", out, r.messages,
             r.chunks, r.valid_bytes, r.input_bytes,
             r.stopped_at.empty() ? "; the input was whole" : "");
  if (!r.stopped_at.empty()) fmt::print("  the input stops at: {}\n", r.stopped_at);
  return kExitOk;
}

// The messages of one topic as JSON lines, decoded by the project's type the channel's schema
// names (every member; sequences whole). Decoding by the file's schema alone, for a type this
// build does not know, is not written yet (docs/recording.md).
int export_json(const std::string& file, const std::string& topic) {
  TypeRegistry registry;
  register_afford_msgs(registry);
  std::map<uint16_t, std::pair<std::unique_ptr<CdrDecoder>, std::shared_ptr<void>>> decoders;
  const TypeSupport* type = nullptr;
  uint64_t n = 0;
  mcap::Reader reader(file);
  reader.read_messages([&](const mcap::Channel& c, const mcap::Schema* sc, const mcap::Message& m) {
    if (c.topic != topic) return;
    auto& d = decoders[c.id];
    if (!d.first) {
      type = sc ? registry.find(sc->name) : nullptr;
      if (!type || c.message_encoding != "cdr")
        throw mcap::McapError(fmt::format(
            "{}: '{}' is of type '{}' ({}), none of this build's: decoding by the file's schema "
            "alone is not written yet",
            file, topic, sc ? sc->name : "no schema", c.message_encoding));
      d = {std::make_unique<CdrDecoder>(*type), type->make_sample()};
    }
    if (!d.first->decode(reinterpret_cast<const uint8_t*>(m.data.data()), m.data.size(),
                         d.second.get()))
      throw mcap::McapError(
          fmt::format("{}: message {} on '{}' is no {}", file, m.sequence, topic, type->name));
    nlohmann::ordered_json j;
    type->to_json(j, d.second.get(), JsonOptions{0});
    std::cout << j.dump() << "\n";
    ++n;
  });
  if (n == 0) throw std::invalid_argument(fmt::format("{} has no message on '{}'", file, topic));
  return kExitOk;
}

}  // namespace

void add_bag_commands(CLI::App& app, int& rc) {
  auto* bag =
      app.add_subcommand("bag", "MCAP recordings: info, export, recover (docs/recording.md)");
  bag->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* i =
      bag->add_subcommand("info", "topics, types, counts, duration, rates and size of a recording");
  i->add_option("file", *file, "MCAP file")->required();
  i->add_flag("--json", *json, "print it as JSON");
  i->callback([&rc, file, json] {
    rc = guarded<mcap::McapError>("afford bag info", [&] { return info(*file, *json); });
  });
  auto topic = std::make_shared<std::string>();
  auto* e = bag->add_subcommand("export", "one topic's messages as JSON lines");
  e->add_option("file", *file, "MCAP file")->required();
  e->add_option("topic", *topic, "topic")->required();
  auto lines = std::make_shared<bool>(true);
  e->add_flag("--json", *lines, "JSON lines (the one format so far)");
  e->callback([&rc, file, topic] {
    rc = guarded<mcap::McapError>("afford bag export", [&] { return export_json(*file, *topic); });
  });
  auto out = std::make_shared<std::string>();
  auto* r = bag->add_subcommand(
      "recover", "rewrite a recording cut short (SIGKILL, a full disk) as a whole file");
  r->add_option("file", *file, "MCAP file cut short")->required();
  r->add_option("-o,--output", *out, "the whole file (default: FILE.recovered.mcap)");
  r->callback([&rc, file, out] {
    rc = guarded<mcap::McapError>("afford bag recover", [&] { return recover(*file, *out); });
  });
}

}  // namespace afford::cli
