#include <afford/viewer/foxglove.hpp>

#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

namespace afford::viewer {
namespace {

using Json = nlohmann::json;

// Little-endian, whatever the host (the spec's byte order).
void put_le(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// A uint32 member of a request; false (with why) when absent or out of range.
bool read_u32(const Json& j, const char* key, uint32_t& out, std::string& why) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_integer()) {
    why = std::string("'") + key + "' must be an integer";
    return false;
  }
  const auto v = it->get<int64_t>();
  if (v < 0 || v > std::numeric_limits<uint32_t>::max()) {
    why = std::string("'") + key + "' is out of the uint32 range";
    return false;
  }
  out = static_cast<uint32_t>(v);
  return true;
}

ClientRequest parse_subscribe(const Json& j) {
  const auto subs = j.find("subscriptions");
  if (subs == j.end() || !subs->is_array())
    return Unsupported{"subscribe: 'subscriptions' must be an array"};
  Subscribe s;
  for (const auto& e : *subs) {
    Subscribe::Entry entry{};
    std::string why;
    if (!e.is_object() || !read_u32(e, "id", entry.subscription_id, why) ||
        !read_u32(e, "channelId", entry.channel_id, why))
      return Unsupported{"subscribe: " + (why.empty() ? "each subscription is an object" : why)};
    s.subscriptions.push_back(entry);
  }
  return s;
}

ClientRequest parse_unsubscribe(const Json& j) {
  const auto ids = j.find("subscriptionIds");
  if (ids == j.end() || !ids->is_array())
    return Unsupported{"unsubscribe: 'subscriptionIds' must be an array"};
  Unsubscribe u;
  for (const auto& e : *ids) {
    if (!e.is_number_integer() || e.get<int64_t>() < 0 ||
        e.get<int64_t>() > std::numeric_limits<uint32_t>::max())
      return Unsupported{"unsubscribe: each subscription id is a uint32"};
    u.subscription_ids.push_back(e.get<uint32_t>());
  }
  return u;
}

}  // namespace

std::string server_info_json(const std::string& name, const std::string& session_id) {
  return Json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", Json::array()},
              {"supportedEncodings", Json::array()},
              {"metadata", Json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  Json list = Json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return Json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_json(const std::vector<uint32_t>& channel_ids) {
  return Json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string status_json(StatusLevel level, const std::string& message) {
  return Json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

ClientRequest parse_client_text(std::string_view text) {
  const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Unsupported{"not a JSON object"};
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return Unsupported{"no 'op'"};
  const auto name = op->get<std::string>();
  if (name == "subscribe") return parse_subscribe(j);
  if (name == "unsubscribe") return parse_unsubscribe(j);
  return Unsupported{"op '" + name + "' is not served (this server streams topics only)"};
}

std::string message_data(uint32_t subscription_id, uint64_t receive_time_ns, const uint8_t* payload,
                         std::size_t size) {
  std::string out;
  out.reserve(kMessageDataHeader + size);
  out.push_back('\x01');
  put_le(out, subscription_id, 4);
  put_le(out, receive_time_ns, 8);
  out.append(reinterpret_cast<const char*>(payload), size);
  return out;
}

}  // namespace afford::viewer
