#pragma once
// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1) as the viewer serves it: the
// JSON messages it sends (serverInfo, advertise, unadvertise, status), the client's requests it
// understands (subscribe, unsubscribe) and the binary Message Data frame. Spec:
// https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md. No sockets and no DDS here.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace afford::viewer {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

/// One stream the server offers: a DDS topic with its type.
struct Channel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;         ///< "cdr": the sample's bytes as a DDS writer sends them
  std::string schema_name;      ///< "afford::msg::Primitives"
  std::string schema;           ///< the type's self-contained IDL text
  std::string schema_encoding;  ///< "omgidl"
  bool operator==(const Channel&) const = default;
};

enum class StatusLevel { info = 0, warning = 1, error = 2 };

std::string server_info_json(const std::string& name, const std::string& session_id);
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<uint32_t>& channel_ids);
std::string status_json(StatusLevel level, const std::string& message);

/// A client's request to start streaming channels, each under an id of the client's choosing.
struct Subscribe {
  struct Entry {
    uint32_t subscription_id;
    uint32_t channel_id;
  };
  std::vector<Entry> subscriptions;
};
struct Unsubscribe {
  std::vector<uint32_t> subscription_ids;
};
/// A request this server does not serve (another op) or cannot read; `why` says which.
struct Unsupported {
  std::string why;
};
using ClientRequest = std::variant<Subscribe, Unsubscribe, Unsupported>;

/// Reads one text message of a client. Malformed JSON, a missing field or a value out of range is
/// Unsupported with the reason, never an exception.
ClientRequest parse_client_text(std::string_view text);

/// The binary Message Data frame: opcode 0x01, the subscription id (uint32 LE), the receive time
/// (uint64 LE, ns since the Unix epoch), then the payload.
std::string message_data(uint32_t subscription_id, uint64_t receive_time_ns, const uint8_t* payload,
                         std::size_t size);
inline constexpr std::size_t kMessageDataHeader = 1 + 4 + 8;

}  // namespace afford::viewer
