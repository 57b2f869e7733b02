#pragma once
// Live view of the components on a DDS domain, from their ComponentStatus heartbeats. A component
// is reported dead when its heartbeat writer loses liveliness (process killed or hung: within
// kHeartbeatLeaseS) and stopped when it disposed its status (clean exit).
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <afford/core/node.hpp>
#include <afford/msg/system_traits.hpp>

namespace afford {

class ComponentMonitor {
 public:
  enum class Liveness { alive, stopped, dead };
  struct Entry {
    msg::ComponentStatus status;  ///< the last heartbeat received
    Liveness liveness = Liveness::alive;
    std::chrono::steady_clock::time_point last_change;
  };
  using Callback = std::function<void(const Entry&)>;

  /// on_change runs on a DDS thread whenever an entry changes liveness or state.
  explicit ComponentMonitor(Node& node, Callback on_change = {});
  ~ComponentMonitor();

  std::vector<Entry> snapshot() const;
  /// The heartbeat writers a status has come from so far.
  std::set<Guid> writers_heard() const;
  /// Waits until pred(snapshot) holds; false on timeout.
  bool wait_until(const std::function<bool(const std::vector<Entry>&)>& pred,
                  std::chrono::milliseconds timeout) const;

 private:
  struct State;
  std::shared_ptr<State> state_;
  Subscription sub_;
};

/// A participant discovery has reported (Node::participants() gives the names only).
struct DiscoveredParticipant {
  Guid guid{};       ///< its endpoints' GUIDs share the first 12 bytes (the prefix)
  std::string name;  ///< a component's instance name, "afford-cli" for the tool
};
std::vector<DiscoveredParticipant> discovered_participants(const Node& node);
/// Whether two GUIDs (endpoints', participants') are of one participant: their 12-byte prefix.
bool same_participant(const Guid& a, const Guid& b);

/// The components of a domain once discovery has settled (`afford component list`, the launcher's
/// check for strays).
struct ComponentCensus {
  std::vector<ComponentMonitor::Entry> entries;
  /// Participants heard of whose endpoints, or whose heartbeat, have not come yet: components that
  /// may still be joining (empty once discovery has settled).
  std::vector<std::string> joining;
};
/// Discovery has no end marker: listens at least kCensusMinWait (longer than a participant's
/// announcement period, 1 s: one that missed the first announcement is heard of by then), then
/// until it has settled (every participant heard of has announced its endpoints, every heartbeat
/// writer's status has come, and nothing changed for kCensusQuiet) or `wait` has passed; stop()
/// ends it early.
inline constexpr std::chrono::milliseconds kCensusMinWait{1500}, kCensusQuiet{300};
ComponentCensus take_census(const Node& node, const ComponentMonitor& monitor,
                            std::chrono::milliseconds wait, const std::function<bool()>& stop = {});

const char* to_string(ComponentMonitor::Liveness l);
const char* to_string(msg::ComponentState s);

}  // namespace afford
