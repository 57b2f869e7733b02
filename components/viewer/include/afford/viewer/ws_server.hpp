#pragma once
// The viewer's HTTP and WebSocket server (Boost.Beast on one thread of its own): static files of
// the web page, and WebSocket connections in the Foxglove subprotocol. Each client has a bounded
// send queue: when a client reads too slowly its oldest data frames are dropped, so a slow client
// never holds up the others or the pipeline (control messages are never dropped). A frame goes
// first when a newer one of its subscription waits: a stream of clouds never pushes out the one IK
// reply or result queued beside it.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <afford/viewer/bridge.hpp>

namespace afford::viewer {

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< listen here; "0.0.0.0" opens it to other PCs
  uint16_t port = 8765;               ///< Foxglove's default; 0: any free port (port() says)
  std::string web_root;               ///< static files ("" : none but the index)
  /// A client's queue of data frames: beyond either bound its oldest frames are dropped.
  std::size_t max_queued_frames = 4;
  std::size_t max_queued_bytes = 64u << 20;
};

/// A response the server holds in memory (made at start: e.g. the robot's description).
struct Page {
  std::string content_type;
  std::string body;
};

struct ServerHandlers {
  std::function<void(ClientId)> on_open;
  std::function<void(ClientId, std::string_view)> on_text;
  std::function<void(ClientId)> on_close;
  /// The channel list, at "/channels" (and at "/" when web_root has no index.html).
  std::function<std::string()> index_html;
  /// Pages by path ("/robot.json"), served before web_root's files.
  std::map<std::string, Page> pages;
  /// Pages made on request (on the server's thread): path and query ("file=..."), nullopt: none
  /// here. It may throw std::invalid_argument: a 400 with its message.
  std::function<std::optional<Page>(const std::string& path, const std::string& query)> dynamic;
};

/// Which waiting frame a client's full queue drops: of the frames from `first` on (the one being
/// written is not), the oldest data frame (a stream: its subscription) that a newer frame of the
/// same stream follows, else (unless superseded_only) the oldest data frame; nullopt when there is
/// none (control messages, stream nullopt, are never dropped).
std::optional<std::size_t> frame_to_drop(const std::vector<std::optional<uint32_t>>& streams,
                                         std::size_t first, bool superseded_only = false);

/// Per client, what it was sent and what was dropped for it.
struct ClientCounters {
  uint64_t data_sent = 0, data_dropped = 0;
};

class WsServer final : public ClientSink {
 public:
  /// Listens at once (throws std::runtime_error naming the address when it cannot: a port in use);
  /// serves from start() on.
  WsServer(ServerOptions options, ServerHandlers handlers);
  void start();
  ~WsServer() override;
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  uint16_t port() const;
  /// Thread-safe; a client that has gone is ignored.
  void send_text(ClientId client, std::string text) override;
  void send_data(ClientId client, uint32_t subscription, std::string frame) override;
  /// Counters of every client connected so far (thread-safe).
  std::map<ClientId, ClientCounters> counters() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace afford::viewer
