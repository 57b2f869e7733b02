#include <afford/core/monitor.hpp>

#include <algorithm>
#include <set>
#include <thread>
#include <tuple>

#include <afford/core/component.hpp>
#include <afford/core/heartbeat.hpp>
#include <afford/core/service.hpp>

namespace afford {

struct ComponentMonitor::State {
  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  std::map<std::string, Entry> entries;
  std::map<Guid, std::set<std::string>> names_of_writer;
  Callback on_change;

  void changed(Entry& e) {
    e.last_change = std::chrono::steady_clock::now();
    if (on_change) on_change(e);
  }
  void mark_writer(const Guid& writer, Liveness l) {
    {
      std::lock_guard lock(mutex);
      auto it = names_of_writer.find(writer);
      if (it == names_of_writer.end()) return;
      for (const auto& n : it->second) {
        auto& e = entries[n];
        if (e.liveness == Liveness::stopped || e.liveness == l) continue;
        e.liveness = l;
        changed(e);
      }
    }
    cv.notify_all();
  }
};

ComponentMonitor::ComponentMonitor(Node& node, Callback on_change)
    : state_(std::make_shared<State>()) {
  state_->on_change = std::move(on_change);
  ReaderCallbacks cb;
  cb.on_sample = [s = state_](const void* p, const SampleInfo& info) {
    const auto& st = *static_cast<const msg::ComponentStatus*>(p);
    {
      std::lock_guard lock(s->mutex);
      s->names_of_writer[info.publication_guid].insert(st.name());
      auto& e = s->entries[st.name()];
      const bool change = e.status.name().empty() || e.status.state() != st.state() ||
                          e.liveness != Liveness::alive || e.status.pid() != st.pid();
      e.status = st;
      e.liveness = Liveness::alive;
      if (change) s->changed(e);
    }
    s->cv.notify_all();
  };
  cb.on_instance_state = [s = state_](const void*, const SampleInfo& info) {
    s->mark_writer(info.publication_guid, info.instance_state == SampleInfo::InstanceState::disposed
                                              ? Liveness::stopped
                                              : Liveness::dead);
  };
  cb.on_liveliness = [s = state_](const Guid& writer, bool alive) {
    s->mark_writer(writer, alive ? Liveness::alive : Liveness::dead);
  };
  Qos q = Qos::state();
  q.liveliness_lease_s = kHeartbeatLeaseS;
  sub_ = node.subscribe_any(kComponentStatusTopic, MessageTraits<msg::ComponentStatus>::support(),
                            std::move(cb), q);
}

ComponentMonitor::~ComponentMonitor() = default;

std::vector<ComponentMonitor::Entry> ComponentMonitor::snapshot() const {
  std::lock_guard lock(state_->mutex);
  std::vector<Entry> out;
  for (const auto& [n, e] : state_->entries) out.push_back(e);
  return out;
}

std::set<Guid> ComponentMonitor::writers_heard() const {
  std::lock_guard lock(state_->mutex);
  std::set<Guid> out;
  for (const auto& [g, names] : state_->names_of_writer) out.insert(g);
  return out;
}

bool same_participant(const Guid& a, const Guid& b) {
  return std::equal(a.begin(), a.begin() + 12, b.begin());
}

namespace {

// The participants that may still be joining: no endpoint announced yet, or a heartbeat writer
// whose status has not come.
std::vector<std::string> still_joining(const std::vector<DiscoveredParticipant>& participants,
                                       const std::vector<EndpointInfo>& endpoints,
                                       const std::set<Guid>& heard) {
  std::vector<std::string> out;
  for (const auto& p : participants) {
    bool announced = false, waiting = false;
    for (const auto& e : endpoints) {
      if (!same_participant(e.guid, p.guid)) continue;
      announced = true;
      waiting |= e.is_writer && e.topic == kComponentStatusTopic && !heard.count(e.guid);
    }
    if (!announced || waiting) out.push_back(p.name);
  }
  return out;
}

}  // namespace

ComponentCensus take_census(const Node& node, const ComponentMonitor& monitor,
                            std::chrono::milliseconds wait, const std::function<bool()>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_change = start;
  std::tuple<size_t, size_t, size_t> last_counts{};
  std::vector<std::string> joining;
  for (;;) {
    const auto participants = discovered_participants(node);
    const auto endpoints = node.endpoints();
    const auto heard = monitor.writers_heard();
    joining = still_joining(participants, endpoints, heard);
    const auto now = Clock::now();
    const std::tuple counts{participants.size(), endpoints.size(), heard.size()};
    if (counts != last_counts) {
      last_counts = counts;
      last_change = now;
    }
    const bool settled =
        joining.empty() && now - start >= kCensusMinWait && now - last_change >= kCensusQuiet;
    if (settled || now - start >= wait || (stop && stop())) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // discovery has no "done" event
  }
  return {monitor.snapshot(), joining};
}

bool ComponentMonitor::wait_until(const std::function<bool(const std::vector<Entry>&)>& pred,
                                  std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(state_->mutex);
  for (;;) {
    std::vector<Entry> snap;
    for (const auto& [n, e] : state_->entries) snap.push_back(e);
    if (pred(snap)) return true;
    if (state_->cv.wait_until(lock, deadline) == std::cv_status::timeout) {
      snap.clear();
      for (const auto& [n, e] : state_->entries) snap.push_back(e);
      return pred(snap);
    }
  }
}

const char* to_string(ComponentMonitor::Liveness l) {
  switch (l) {
    case ComponentMonitor::Liveness::alive:
      return "alive";
    case ComponentMonitor::Liveness::stopped:
      return "stopped";
    default:
      return "dead";
  }
}

const char* to_string(msg::ComponentState s) {
  switch (s) {
    case msg::COMPONENT_CONFIGURING:
      return "configuring";
    case msg::COMPONENT_ACTIVE:
      return "active";
    case msg::COMPONENT_SHUTTING_DOWN:
      return "shutting-down";
    case msg::COMPONENT_FINISHED:
      return "finished";
    default:
      return "failed";
  }
}

const char* to_string(CallStatus s) {
  switch (s) {
    case CallStatus::ok:
      return "ok";
    case CallStatus::no_server:
      return "no server";
    case CallStatus::timeout:
      return "timeout";
    case CallStatus::server_error:
      return "server error";
    default:
      return "bad request";
  }
}

}  // namespace afford
