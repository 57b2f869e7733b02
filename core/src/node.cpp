// Fast DDS behind afford's Node API. docs/fastdds.md lists the measured traps of Fast DDS 2.9 that
// the choices below avoid.
#include <afford/core/monitor.hpp>
#include <afford/core/node.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/format.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <afford/core/log.hpp>
#include <afford/core/shm_cleanup.hpp>

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace afford {
namespace {

// Participants per host that unicast discovery (initial peers) reaches; see NodeImpl.
constexpr uint32_t kMaxParticipantsPerHost = 32;

Guid to_guid(const fdds::InstanceHandle_t& h) {
  Guid g{};
  const frtps::octet* v = h.value;
  std::copy(v, v + 16, g.begin());
  return g;
}

Guid to_guid(const frtps::GUID_t& guid) {
  Guid g{};
  std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, g.begin());
  std::copy(guid.entityId.value, guid.entityId.value + 4, g.begin() + 12);
  return g;
}

int64_t to_ns(const frtps::Time_t& t) {
  return t.to_ns();
}

// Counts matched endpoints and remembers which, for wait_matched and writer_matched_with.
class MatchState {
 public:
  void update(const fdds::InstanceHandle_t& handle, int change) {
    {
      std::lock_guard lock(mutex_);
      if (change > 0) {
        peers_.insert(to_guid(handle));
      } else if (change < 0) {
        peers_.erase(to_guid(handle));
      }
    }
    cv_.notify_all();
  }
  std::size_t count() const {
    std::lock_guard lock(mutex_);
    return peers_.size();
  }
  bool contains(const Guid& g) const {
    std::lock_guard lock(mutex_);
    return peers_.count(g) != 0;
  }
  bool wait(std::size_t n, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return peers_.size() >= n; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::set<Guid> peers_;
};

// The same policies for writers and readers (DataWriterQos and DataReaderQos share these members).
template <class EndpointQos>
void apply_common(const Qos& q, EndpointQos& e) {
  e.reliability().kind = q.reliability == Qos::Reliability::reliable
                             ? fdds::RELIABLE_RELIABILITY_QOS
                             : fdds::BEST_EFFORT_RELIABILITY_QOS;
  e.durability().kind = q.durability == Qos::Durability::transient_local
                            ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : fdds::VOLATILE_DURABILITY_QOS;
  auto& res = e.resource_limits();
  // 0 is unlimited in Fast DDS. Its default of 10 instances would cap keyed topics (one instance
  // per component), and its per-instance limits made the first write of a keyed sample fail.
  res.max_instances = 0;
  if (q.history == Qos::History::keep_all) {
    e.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    res.max_samples = q.max_samples;
    res.max_samples_per_instance = q.max_samples;
  } else {
    e.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    e.history().depth = q.depth;
    res.max_samples = 0;
    res.max_samples_per_instance = 0;
  }
  if (q.liveliness_lease_s > 0) {
    // MANUAL_BY_TOPIC: every write asserts liveliness. With AUTOMATIC, Fast DDS 2.9 ties a remote
    // writer's liveliness to its participant's 20 s lease, so a killed process went unnoticed for
    // that long; this way it is noticed within the lease, and so is a writer thread that hangs.
    // Fast DDS watches liveliness only for readers that request a finite lease (>= the offered
    // one).
    e.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    e.liveliness().lease_duration = eprosima::fastrtps::Duration_t(q.liveliness_lease_s);
  }
  if (q.data_sharing) {
    e.data_sharing().automatic();
  } else {
    // AUTO would enable it silently for bounded types; it needs care (see the notes), so opt in
    // only.
    e.data_sharing().off();
  }
}

// Reliable repairs wait for the writer's heartbeat; Fast DDS's 3 s default turns one dropped
// fragment of a large sample into a 3 s stall.
const eprosima::fastrtps::Duration_t kHeartbeatPeriod{0, 50'000'000};

}  // namespace

namespace detail {

// Seconds between a participant's periodic announcements (Fast DDS's default: 3).
constexpr double kAnnouncementPeriodS = 1.0;

// Records what discovery reports, so tools can list topics and match a writer's QoS.
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                frtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex);
    const Guid g = to_guid(info.info.m_guid);
    if (info.status == frtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
        info.status == frtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
      participants[g] = info.info.m_participantName.to_string();
    } else {
      participants.erase(g);
      // Endpoints of a participant that is gone are gone too.
      for (auto it = endpoints.begin(); it != endpoints.end();) {
        it = std::equal(g.begin(), g.begin() + 12, it->first.begin()) ? endpoints.erase(it)
                                                                      : std::next(it);
      }
    }
    cv.notify_all();
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              frtps::WriterDiscoveryInfo&& info) override {
    const auto& d = info.info;
    update(info.status == frtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
               info.status == frtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER,
           to_guid(d.guid()), d.topicName().to_string(), d.typeName().to_string(), true,
           d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS,
           d.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               frtps::ReaderDiscoveryInfo&& info) override {
    const auto& d = info.info;
    update(info.status == frtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
               info.status == frtps::ReaderDiscoveryInfo::CHANGED_QOS_READER,
           to_guid(d.guid()), d.topicName().to_string(), d.typeName().to_string(), false,
           d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS,
           d.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS);
  }
  void update(bool present, const Guid& g, std::string topic, std::string type, bool writer,
              bool reliable, bool durable) {
    {
      std::lock_guard lock(mutex);
      if (present) {
        EndpointInfo e;
        e.topic = std::move(topic);
        e.type = std::move(type);
        e.is_writer = writer;
        e.guid = g;
        e.reliability = reliable ? Qos::Reliability::reliable : Qos::Reliability::best_effort;
        e.durability = durable ? Qos::Durability::transient_local : Qos::Durability::volatile_;
        endpoints[g] = std::move(e);
      } else {
        endpoints.erase(g);
      }
    }
    cv.notify_all();
  }

  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  std::map<Guid, EndpointInfo> endpoints;
  std::map<Guid, std::string> participants;
};

class NodeImpl {
 public:
  NodeImpl(const Node::Options& options);
  ~NodeImpl();

  fdds::Topic* acquire_topic(const std::string& name, const TypeSupport& type);
  void release_topic(const std::string& name);

  std::string name;
  int domain_id = 0;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  DiscoveryListener discovery;

 private:
  std::mutex mutex_;
  std::map<std::string, std::pair<fdds::Topic*, int>> topics_;
};

namespace {

// Fast DDS writes a participant's whole shared-memory segment when it creates it (`du` counts
// each 64 MiB segment in full), and a tmpfs that cannot hold it turns that write into SIGBUS: a
// crash at start (seen with a 16 MiB /dev/shm; Docker's default is 64 MiB). Its ports take a
// few 52 KiB files per host more: 1 MiB of room beyond the segment covers them.
constexpr const char* kShmDir = "/dev/shm";

// Serialises "is there room?" and the creation of the segment among the processes that share one
// /dev/shm (a flock on the directory itself: nothing is left behind), so that two starting at once
// do not both count the same room. Bounded: a process stuck while it holds the lock must not stop
// the others, so after kShmRoomLockWait a node goes on without it.
constexpr auto kShmRoomLockWait = std::chrono::seconds(5);
class ShmRoomLock {
 public:
  ShmRoomLock() : fd_(::open(kShmDir, O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) return;
    const auto deadline = std::chrono::steady_clock::now() + kShmRoomLockWait;
    while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno != EWOULDBLOCK || std::chrono::steady_clock::now() > deadline) {
        AFFORD_LOG_WARN("{}: not locked ({}): the room check may race", kShmDir,
                        errno == EWOULDBLOCK ? fmt::format("held for {} s by another process",
                                                           kShmRoomLockWait.count())
                                             : std::string("flock failed"));
        release();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  ~ShmRoomLock() { release(); }
  ShmRoomLock(const ShmRoomLock&) = delete;
  ShmRoomLock& operator=(const ShmRoomLock&) = delete;
  void release() {
    if (fd_ >= 0) ::close(fd_);  // also drops the lock
    fd_ = -1;
  }

 private:
  int fd_;
};

// Shared memory only where /dev/shm has room for this participant's segment, after removing what
// dead processes left there (every start does: a crashed or killed process leaves its 64 MB
// segment, ~1 GB piled up over a fuzzing run); else UDP alone, said in the log, or an error naming
// the problem when shared memory is the only transport. Called under a ShmRoomLock held until the
// segment exists.
void fit_shared_memory(TransportOptions& t, const std::string& name) {
  const uint64_t need = t.shm_room_bytes();
  const auto cleaned = shm::clean_stale(kShmDir);
  if (!cleaned.removed.empty())
    AFFORD_LOG_INFO("{}: removed {} files that dead processes left in {}", name,
                    cleaned.removed.size(), kShmDir);
  const auto room = shm::available_bytes(kShmDir);
  if (!room || *room >= need) return;  // nothing to examine: Fast DDS reports what it finds
  const auto mib = [](uint64_t b) { return static_cast<double>(b) / (1u << 20); };
  const std::string problem = fmt::format(
      "{} has {:.1f} MiB free, a participant's shared-memory segment needs {:.1f} MiB "
      "(AFFORD_SHM_SEGMENT_MB; give a container more with `docker run --shm-size`)",
      kShmDir, mib(*room), mib(need));
  if (!t.udp) throw DdsError(fmt::format("cannot use shared memory: {}", problem));
  AFFORD_LOG_WARN("{}: {}: shared memory off, UDP on {} only", name, problem,
                  fmt::join(t.interfaces, ","));
  t.shm = false;
}

}  // namespace

NodeImpl::NodeImpl(const Node::Options& options) : name(options.name) {
  domain_id = options.domain_id ? *options.domain_id : domain_id_from_environment();
  if (domain_id < 0 || domain_id > 232) {
    throw DdsError(fmt::format("DDS domain id {} is out of range 0..232", domain_id));
  }
  TransportOptions t =
      options.transport ? *options.transport : TransportOptions::from_environment();
  if (!t.shm && !t.udp) throw DdsError("no transport enabled (neither shm nor udp)");
  std::optional<ShmRoomLock> room_lock;
  if (t.shm) {
    room_lock.emplace();
    fit_shared_memory(t, name);
  }

  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
  pq.name(name);
  // A participant that misses another's first announcement hears of it at the next periodic one:
  // Fast DDS's 3 s period made 1 discovery in 5-15 take ~2.6 s (docs/fastdds.md), and a tool's
  // census of a domain incomplete (`afford component list`). One DATA(p) a second per participant
  // costs nothing on a robot PC's loopback.
  pq.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(kAnnouncementPeriodS);
  pq.transport().use_builtin_transports = false;
  if (t.shm) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(t.shm_segment_bytes);
    pq.transport().user_transports.push_back(shm);
  }
  if (t.udp) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = t.interfaces;
    udp->sendBufferSize = t.udp_buffer_bytes;
    udp->receiveBufferSize = t.udp_buffer_bytes;
    pq.transport().user_transports.push_back(udp);
    pq.transport().send_socket_buffer_size = t.udp_buffer_bytes;
    pq.transport().listen_socket_buffer_size = t.udp_buffer_bytes;
    // Initial peers without a port are reached at the well-known ports of participant ids
    // 0..range-1 on each peer; Fast DDS's default (4) leaves the 5th participant of a robot PC
    // undiscovered by those of another PC. A scenario host runs a dozen or so.
    if (!t.peers.empty()) udp->maxInitialPeersRange = kMaxParticipantsPerHost;
    for (const auto& peer : t.peers) {
      frtps::Locator_t loc;
      const auto colon = peer.find(':');
      eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, peer.substr(0, colon));
      if (colon != std::string::npos)
        loc.port = static_cast<uint32_t>(std::stoul(peer.substr(colon + 1)));
      pq.wire_protocol().builtin.initialPeersList.push_back(loc);
    }
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant = factory->create_participant(domain_id, pq, &discovery, fdds::StatusMask::none());
  room_lock.reset();  // the segment is made (and written) while the participant is created
  if (participant == nullptr) {
    throw DdsError(fmt::format("cannot create a DDS participant on domain {} (transport {}{}{})",
                               domain_id, t.shm ? "shm" : "", t.shm && t.udp ? "+" : "",
                               t.udp ? "udp" : ""));
  }
  publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher == nullptr || subscriber == nullptr) {
    participant->delete_contained_entities();
    factory->delete_participant(participant);
    throw DdsError("cannot create the DDS publisher/subscriber");
  }
}

NodeImpl::~NodeImpl() {
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

fdds::Topic* NodeImpl::acquire_topic(const std::string& topic, const TypeSupport& type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(topic); it != topics_.end()) {
    if (it->second.first->get_type_name() != type.name) {
      throw DdsError(fmt::format("topic '{}' is already used with type {} in this process, not {}",
                                 topic, it->second.first->get_type_name(), type.name));
    }
    ++it->second.second;
    return it->second.first;
  }
  if (participant->find_type(std::string(type.name)).empty()) {  // first use of the type here
    fdds::TypeSupport ts(type.make_topic_type().release());
    if (ts.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw DdsError(fmt::format("cannot register type {}", type.name));
    }
  }
  fdds::Topic* t =
      participant->create_topic(topic, std::string(type.name), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr)
    throw DdsError(fmt::format("cannot create topic '{}' of type {}", topic, type.name));
  topics_[topic] = {t, 1};
  return t;
}

void NodeImpl::release_topic(const std::string& topic) {
  std::lock_guard lock(mutex_);
  auto it = topics_.find(topic);
  if (it == topics_.end()) return;
  if (--it->second.second == 0) {
    participant->delete_topic(it->second.first);
    topics_.erase(it);
  }
}

class WriterImpl : public fdds::DataWriterListener {
 public:
  WriterImpl(std::shared_ptr<NodeImpl> node, std::string topic)
      : node_(std::move(node)), topic_(std::move(topic)) {}
  ~WriterImpl() override {
    if (writer_) {
      writer_->set_listener(nullptr);
      node_->publisher->delete_datawriter(writer_);
    }
    node_->release_topic(topic_);
  }
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    match_.update(s.last_subscription_handle, s.current_count_change);
  }
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& s) override {
    AFFORD_LOG_WARN("topic '{}': a reader requests QoS this writer does not offer (policy id {})",
                    topic_, s.last_policy_id);
  }

  std::shared_ptr<NodeImpl> node_;
  std::string topic_;
  fdds::DataWriter* writer_ = nullptr;
  MatchState match_;
  bool keep_all_ = false;
  std::atomic<uint64_t> failed_writes_{0};
};

std::shared_ptr<WriterImpl> make_writer(const std::shared_ptr<NodeImpl>& node,
                                        const std::string& topic, const TypeSupport& type,
                                        const Qos& qos) {
  fdds::Topic* t = node->acquire_topic(topic, type);
  auto w = std::make_shared<WriterImpl>(node, topic);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(qos, wq);
  wq.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
  // Large samples (point clouds) must be fragmented; the synchronous mode does that in 2.9, and
  // keeps latency lowest.
  wq.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  w->keep_all_ = qos.history == Qos::History::keep_all;
  w->writer_ = node->publisher->create_datawriter(t, wq, w.get(), fdds::StatusMask::all());
  if (w->writer_ == nullptr) {
    throw DdsError(fmt::format("cannot create a writer on topic '{}' ({})", topic, type.name));
  }
  return w;
}

bool writer_write(WriterImpl& w, const void* sample) {
  // KEEP_ALL writes sometimes return TIMEOUT at once under full load (notes, trap 3): retry a few
  // times.
  const int attempts = w.keep_all_ ? 5 : 1;
  for (int i = 0; i < attempts; ++i) {
    if (w.writer_->write(const_cast<void*>(sample))) return true;
  }
  if (w.failed_writes_.fetch_add(1) % 1000 == 0) {
    AFFORD_LOG_WARN("topic '{}': DDS refused a sample ({} refused so far)", w.topic_,
                    w.failed_writes_.load());
  }
  return false;
}

bool writer_dispose(WriterImpl& w, const void* sample) {
  return w.writer_->dispose(const_cast<void*>(sample), fdds::HANDLE_NIL) ==
         ReturnCode_t::RETCODE_OK;
}
std::size_t writer_matched(const WriterImpl& w) {
  return w.match_.count();
}
bool writer_wait_matched(const WriterImpl& w, std::size_t n, std::chrono::milliseconds timeout) {
  return w.match_.wait(n, timeout);
}
const std::string& writer_topic(const WriterImpl& w) {
  return w.topic_;
}
Guid writer_guid(const WriterImpl& w) {
  return to_guid(w.writer_->guid());
}
bool writer_matched_with(const WriterImpl& w, const Guid& reader) {
  return w.match_.contains(reader);
}
bool writer_wait_acknowledged(const WriterImpl& w, std::chrono::milliseconds timeout) {
  const auto ms = timeout.count();
  return w.writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
             static_cast<int32_t>(ms / 1000), static_cast<uint32_t>(ms % 1000) * 1'000'000)) ==
         ReturnCode_t::RETCODE_OK;
}

class ReaderImpl : public fdds::DataReaderListener {
 public:
  ReaderImpl(std::shared_ptr<NodeImpl> node, std::string topic, ReaderCallbacks cb)
      : node_(std::move(node)), topic_(std::move(topic)), cb_(std::move(cb)) {}
  ~ReaderImpl() override {
    if (reader_) {
      reader_->set_listener(nullptr);
      node_->subscriber->delete_datareader(reader_);
    }
    if (sample_) type_->deleteData(sample_);
    node_->release_topic(topic_);
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample_, &info) == ReturnCode_t::RETCODE_OK) {
      SampleInfo si;
      si.valid_data = info.valid_data;
      si.instance_state = info.instance_state == fdds::ALIVE_INSTANCE_STATE
                              ? SampleInfo::InstanceState::alive
                          : info.instance_state == fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE
                              ? SampleInfo::InstanceState::disposed
                              : SampleInfo::InstanceState::no_writers;
      si.source_timestamp_ns = to_ns(info.source_timestamp);
      si.reception_timestamp_ns = to_ns(info.reception_timestamp);
      si.publication_guid = to_guid(info.publication_handle);
      if (info.valid_data) {
        if (cb_.on_cdr) pass_cdr(si);
        if (cb_.on_sample) cb_.on_sample(sample_, si);
      } else if (cb_.on_instance_state) {
        cb_.on_instance_state(sample_, si);
      }
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    match_.update(s.last_publication_handle, s.current_count_change);
    if (cb_.on_matched) cb_.on_matched(s.current_count);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    if (!cb_.on_liveliness) return;
    if (s.alive_count_change < 0) cb_.on_liveliness(to_guid(s.last_publication_handle), false);
    if (s.alive_count_change > 0) cb_.on_liveliness(to_guid(s.last_publication_handle), true);
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& s) override {
    AFFORD_LOG_WARN("topic '{}': a writer offers QoS incompatible with this reader (policy id {})",
                    topic_, s.last_policy_id);
  }

  // The sample as its type serializes it: the bytes a writer of the type sends (re-encoded from the
  // typed sample, which is all the DataReader hands out).
  void pass_cdr(const SampleInfo& si) {
    const uint32_t bound = type_->getSerializedSizeProvider(sample_)();
    if (cdr_.max_size < bound) cdr_.reserve(bound);
    cdr_.length = 0;
    if (!type_->serialize(sample_, &cdr_)) {
      AFFORD_LOG_WARN("topic '{}': a sample could not be serialized again ({} bytes bound)", topic_,
                      bound);
      return;
    }
    cb_.on_cdr(cdr_.data, cdr_.length, si);
  }

  std::shared_ptr<NodeImpl> node_;
  std::string topic_;
  ReaderCallbacks cb_;
  eprosima::fastrtps::rtps::SerializedPayload_t cdr_;  // reused: a cloud's buffer stays
  fdds::DataReader* reader_ = nullptr;
  fdds::TypeSupport type_;
  void* sample_ = nullptr;  // reused for every sample: a cloud's buffers are not reallocated
  MatchState match_;
};

std::shared_ptr<ReaderImpl> make_reader(const std::shared_ptr<NodeImpl>& node,
                                        const std::string& topic, const TypeSupport& type,
                                        const Qos& qos, ReaderCallbacks callbacks) {
  fdds::Topic* t = node->acquire_topic(topic, type);
  auto r = std::make_shared<ReaderImpl>(node, topic, std::move(callbacks));
  r->type_ = node->participant->find_type(std::string(type.name));
  r->sample_ = r->type_->createData();
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(qos, rq);
  r->reader_ = node->subscriber->create_datareader(t, rq, r.get(), fdds::StatusMask::all());
  if (r->reader_ == nullptr) {
    throw DdsError(fmt::format("cannot create a reader on topic '{}' ({})", topic, type.name));
  }
  return r;
}

std::size_t reader_matched(const ReaderImpl& r) {
  return r.match_.count();
}
bool reader_wait_matched(const ReaderImpl& r, std::size_t n, std::chrono::milliseconds timeout) {
  return r.match_.wait(n, timeout);
}
Guid reader_guid(const ReaderImpl& r) {
  return to_guid(r.reader_->guid());
}

}  // namespace detail

Node::Node(const Options& options) : impl_(std::make_shared<detail::NodeImpl>(options)) {}
Node::~Node() = default;
std::vector<EndpointInfo> Node::endpoints() const {
  std::lock_guard lock(impl_->discovery.mutex);
  std::vector<EndpointInfo> out;
  for (const auto& [g, e] : impl_->discovery.endpoints) out.push_back(e);
  return out;
}

bool Node::wait_for_endpoints(const std::function<bool(const std::vector<EndpointInfo>&)>& pred,
                              std::chrono::milliseconds timeout) const {
  auto& d = impl_->discovery;
  const auto snapshot = [&] {
    std::vector<EndpointInfo> out;
    for (const auto& [g, e] : d.endpoints) out.push_back(e);
    return out;
  };
  std::unique_lock lock(d.mutex);
  return d.cv.wait_for(lock, timeout, [&] { return pred(snapshot()); });
}

std::vector<std::string> Node::participants() const {
  std::lock_guard lock(impl_->discovery.mutex);
  std::vector<std::string> out;
  for (const auto& [g, n] : impl_->discovery.participants) out.push_back(n);
  return out;
}

std::vector<DiscoveredParticipant> discovered_participants(const Node& node) {
  std::lock_guard lock(node.impl()->discovery.mutex);
  std::vector<DiscoveredParticipant> out;
  for (const auto& [g, n] : node.impl()->discovery.participants) out.push_back({g, n});
  return out;
}

int Node::domain_id() const {
  return impl_->domain_id;
}
const std::string& Node::name() const {
  return impl_->name;
}
Guid Node::guid() const {
  return to_guid(impl_->participant->guid());
}

Stamp now_stamp() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return Stamp{static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

std::string guid_to_string(const Guid& g) {
  std::string s;
  for (std::size_t i = 0; i < g.size(); ++i) {
    s += fmt::format("{:02x}", g[i]);
    if (i == 11) s += '.';
  }
  return s;
}

}  // namespace afford
