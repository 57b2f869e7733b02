#pragma once
// What the viewer's Foxglove WebSocket clients see, independent of sockets and DDS: the channels on
// offer, each client's subscriptions, and which topics must be read because someone watches them.
// The server calls open/close/on_text from its thread; offer() and deliver() come from others.
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <afford/viewer/foxglove.hpp>

namespace afford::viewer {

using ClientId = uint64_t;

/// Where the bridge's messages go (the WebSocket server).
class ClientSink {
 public:
  virtual ~ClientSink() = default;
  virtual void send_text(ClientId client, std::string text) = 0;
  /// A Message Data frame of one subscription: the server may drop it for a client that reads too
  /// slowly (an older frame of the same subscription first).
  virtual void send_data(ClientId client, uint32_t subscription, std::string frame) = 0;
};

class Bridge {
 public:
  Bridge(ClientSink& sink, std::string server_name, std::string session_id);

  /// The channels on offer now (their ids are the bridge's to give): new ones are advertised to
  /// every client, those gone unadvertised (and their subscriptions end).
  void offer(const std::vector<Channel>& channels);
  std::vector<Channel> channels() const;

  void open(ClientId client);
  void close(ClientId client);
  void on_text(ClientId client, std::string_view text);

  /// Topics at least one client subscribes to.
  std::set<std::string> wanted_topics() const;
  bool is_wanted(const std::string& topic) const;
  /// Called (without the bridge's lock) when wanted_topics() changed.
  void set_on_wanted_changed(std::function<void()> f) { on_wanted_changed_ = std::move(f); }

  /// A sample of `topic`, sent to every client subscribed to its channel.
  void deliver(const std::string& topic, uint64_t receive_time_ns, const uint8_t* cdr,
               std::size_t size);

 private:
  struct Client {
    std::map<uint32_t, uint32_t> subscriptions;  // subscription id -> channel id
  };
  uint32_t id_for(const Channel& c);
  void subscribe(ClientId id, Client& client, const Subscribe& s);
  std::set<std::string> wanted_locked() const;
  /// Runs change(lock held), then on_wanted_changed_ (lock released) if the wanted topics changed.
  template <class F>
  void changing_wanted(F change);

  ClientSink& sink_;
  std::string name_, session_;
  mutable std::mutex mutex_;
  std::map<uint32_t, Channel> offered_;  // by channel id
  std::map<std::string, uint32_t> ids_;  // topic + schema -> id, kept: ids are reused
  uint32_t next_id_ = 1;
  std::map<ClientId, Client> clients_;
  std::function<void()> on_wanted_changed_;
};

}  // namespace afford::viewer
