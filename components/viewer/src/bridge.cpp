#include <afford/viewer/bridge.hpp>

#include <fmt/format.h>

namespace afford::viewer {

Bridge::Bridge(ClientSink& sink, std::string server_name, std::string session_id)
    : sink_(sink), name_(std::move(server_name)), session_(std::move(session_id)) {}

// The same topic with the same schema keeps its id when it goes and comes back (the spec allows a
// reused id only then).
uint32_t Bridge::id_for(const Channel& c) {
  const std::string key = c.topic + '\n' + c.schema_name + '\n' + c.schema;
  const auto [it, added] = ids_.try_emplace(key, next_id_);
  if (added) ++next_id_;
  return it->second;
}

template <class F>
void Bridge::changing_wanted(F change) {
  bool changed = false;
  {
    std::lock_guard lock(mutex_);
    const auto before = wanted_locked();
    change();
    changed = wanted_locked() != before;
  }
  if (changed && on_wanted_changed_) on_wanted_changed_();
}

void Bridge::offer(const std::vector<Channel>& channels) {
  changing_wanted([&] {
    std::vector<Channel> added;
    std::vector<uint32_t> removed;
    std::map<uint32_t, Channel> now;
    for (Channel c : channels) {
      c.id = id_for(c);
      if (!offered_.count(c.id)) added.push_back(c);
      now[c.id] = std::move(c);
    }
    for (const auto& [id, c] : offered_)
      if (!now.count(id)) removed.push_back(id);
    offered_ = std::move(now);
    for (auto& [client_id, client] : clients_)
      std::erase_if(client.subscriptions, [&](const auto& s) { return !offered_.count(s.second); });
    for (const auto& [client_id, client] : clients_) {
      if (!removed.empty()) sink_.send_text(client_id, unadvertise_json(removed));
      if (!added.empty()) sink_.send_text(client_id, advertise_json(added));
    }
  });
}

std::vector<Channel> Bridge::channels() const {
  std::lock_guard lock(mutex_);
  std::vector<Channel> out;
  for (const auto& [id, c] : offered_) out.push_back(c);
  return out;
}

void Bridge::open(ClientId client) {
  std::lock_guard lock(mutex_);
  clients_[client] = Client{};
  sink_.send_text(client, server_info_json(name_, session_));
  std::vector<Channel> all;
  for (const auto& [id, c] : offered_) all.push_back(c);
  sink_.send_text(client, advertise_json(all));  // at least one advertise, even if empty
}

void Bridge::close(ClientId client) {
  changing_wanted([&] { clients_.erase(client); });
}

void Bridge::subscribe(ClientId id, Client& client, const Subscribe& s) {
  for (const auto& e : s.subscriptions) {
    if (!offered_.count(e.channel_id)) {
      sink_.send_text(id, status_json(StatusLevel::error,
                                      fmt::format("subscribe: no channel {}", e.channel_id)));
    } else if (client.subscriptions.count(e.subscription_id)) {
      sink_.send_text(
          id, status_json(StatusLevel::error, fmt::format("subscribe: subscription id {} is in use",
                                                          e.subscription_id)));
    } else {
      client.subscriptions[e.subscription_id] = e.channel_id;
    }
  }
}

void Bridge::on_text(ClientId client, std::string_view text) {
  const ClientRequest request = parse_client_text(text);
  changing_wanted([&] {
    const auto it = clients_.find(client);
    if (it == clients_.end()) return;
    if (const auto* s = std::get_if<Subscribe>(&request)) {
      subscribe(client, it->second, *s);
    } else if (const auto* u = std::get_if<Unsubscribe>(&request)) {
      for (const auto id : u->subscription_ids) it->second.subscriptions.erase(id);
    } else {
      sink_.send_text(client,
                      status_json(StatusLevel::warning, std::get<Unsupported>(request).why));
    }
  });
}

std::set<std::string> Bridge::wanted_locked() const {
  std::set<std::string> topics;
  for (const auto& [id, client] : clients_)
    for (const auto& [sub, channel] : client.subscriptions)
      topics.insert(offered_.at(channel).topic);
  return topics;
}

std::set<std::string> Bridge::wanted_topics() const {
  std::lock_guard lock(mutex_);
  return wanted_locked();
}

bool Bridge::is_wanted(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  for (const auto& [id, client] : clients_)
    for (const auto& [sub, channel] : client.subscriptions)
      if (offered_.at(channel).topic == topic) return true;
  return false;
}

void Bridge::deliver(const std::string& topic, uint64_t receive_time_ns, const uint8_t* cdr,
                     std::size_t size) {
  std::lock_guard lock(mutex_);
  for (const auto& [client_id, client] : clients_)
    for (const auto& [sub, channel] : client.subscriptions)
      if (offered_.at(channel).topic == topic)
        sink_.send_data(client_id, sub, message_data(sub, receive_time_ns, cdr, size));
}

}  // namespace afford::viewer
