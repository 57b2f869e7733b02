#pragma once
// The component runtime's DDS node: one DomainParticipant per process, typed publishers and
// subscriptions of the project's IDL types. No Fast DDS header is included here; the entities live
// behind detail:: handles defined in core/src.
//
// Threading: subscription callbacks run on the DDS receive threads of the node. Callbacks of one
// subscription never run concurrently with each other; keep them short (hand long work to a thread
// of your own) because they hold up that subscription's delivery.
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <afford/core/message_traits.hpp>
#include <afford/core/qos.hpp>
#include <afford/core/transport.hpp>

namespace afford {

/// A DDS entity could not be created (bad domain id, transport failure, incompatible type).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Guid = std::array<uint8_t, 16>;

struct SampleInfo {
  enum class InstanceState { alive, disposed, no_writers };
  bool valid_data = true;  ///< false: only the instance state changed (no sample)
  InstanceState instance_state = InstanceState::alive;
  int64_t source_timestamp_ns = 0;     ///< writer's clock, ns since the epoch
  int64_t reception_timestamp_ns = 0;  ///< reader's clock
  Guid publication_guid{};             ///< the writer that sent it
};

/// Everything a subscription can be told. Only on_sample is needed for data.
struct ReaderCallbacks {
  std::function<void(const void* sample, const SampleInfo& info)> on_sample;
  /// An instance was disposed or lost all its writers (keyed types; valid_data == false).
  std::function<void(const void* key_sample, const SampleInfo& info)> on_instance_state;
  /// A matched writer's liveliness was lost (alive == false) or regained.
  std::function<void(const Guid& writer, bool alive)> on_liveliness;
  /// Number of matched writers changed.
  std::function<void(int matched)> on_matched;
  /// The sample's CDR bytes as a writer of its type puts them on the wire: the 4-byte
  /// encapsulation header (CDR, little endian), then the data. For tools that pass samples on
  /// without knowing their type (the viewer's Foxglove channels, a recorder). Called before
  /// on_sample; the bytes are valid during the call.
  std::function<void(const uint8_t* cdr, std::size_t size, const SampleInfo& info)> on_cdr;
};

/// An endpoint of another participant, learnt from DDS discovery (for tools: topic list, echo).
struct EndpointInfo {
  std::string topic;
  std::string type;
  bool is_writer = false;
  Guid guid{};
  Qos::Reliability reliability = Qos::Reliability::best_effort;
  Qos::Durability durability = Qos::Durability::volatile_;
};

/// A reader's QoS that matches `writer` (asks no more than it offers) and, when it offers transient
/// local, gets its last samples at once (tools that read any topic: echo, the viewer).
inline Qos reader_qos_matching(const EndpointInfo& writer, int32_t depth = 100) {
  Qos q = Qos::sensor(depth);
  q.reliability = writer.reliability;
  q.durability = writer.durability;
  return q;
}

namespace detail {
class NodeImpl;
class WriterImpl;
class ReaderImpl;

std::shared_ptr<WriterImpl> make_writer(const std::shared_ptr<NodeImpl>& node,
                                        const std::string& topic, const TypeSupport& type,
                                        const Qos& qos);
bool writer_write(WriterImpl& w, const void* sample);
bool writer_dispose(WriterImpl& w, const void* sample);
std::size_t writer_matched(const WriterImpl& w);
bool writer_wait_matched(const WriterImpl& w, std::size_t n, std::chrono::milliseconds timeout);
const std::string& writer_topic(const WriterImpl& w);
Guid writer_guid(const WriterImpl& w);
/// Whether the writer is matched with the reader of this GUID.
bool writer_matched_with(const WriterImpl& w, const Guid& reader);
bool writer_wait_acknowledged(const WriterImpl& w, std::chrono::milliseconds timeout);

std::shared_ptr<ReaderImpl> make_reader(const std::shared_ptr<NodeImpl>& node,
                                        const std::string& topic, const TypeSupport& type,
                                        const Qos& qos, ReaderCallbacks callbacks);
std::size_t reader_matched(const ReaderImpl& r);
bool reader_wait_matched(const ReaderImpl& r, std::size_t n, std::chrono::milliseconds timeout);
Guid reader_guid(const ReaderImpl& r);
}  // namespace detail

/// Typed writer of one topic. Default-constructed: empty; destroying it deletes the DDS writer.
template <Message T>
class Publisher {
 public:
  Publisher() = default;
  explicit Publisher(std::shared_ptr<detail::WriterImpl> impl) : impl_(std::move(impl)) {}

  /// Sends a sample. False if DDS refused it (reliable history full for longer than its blocking
  /// time); the reason is logged.
  bool publish(const T& sample) { return detail::writer_write(*impl_, &sample); }
  /// Disposes the instance of `key_sample` (keyed types): readers see it as gone.
  bool dispose(const T& key_sample) { return detail::writer_dispose(*impl_, &key_sample); }
  std::size_t matched_subscriptions() const { return detail::writer_matched(*impl_); }
  /// Waits until at least n readers are matched; false on timeout.
  bool wait_for_subscriptions(std::size_t n, std::chrono::milliseconds timeout) const {
    return detail::writer_wait_matched(*impl_, n, timeout);
  }
  /// Reliable writers: waits until every matched reader acknowledged what was sent.
  bool flush(std::chrono::milliseconds timeout) const {
    return detail::writer_wait_acknowledged(*impl_, timeout);
  }
  const std::string& topic() const { return detail::writer_topic(*impl_); }
  Guid guid() const { return detail::writer_guid(*impl_); }
  explicit operator bool() const { return impl_ != nullptr; }
  void reset() { impl_.reset(); }
  detail::WriterImpl& impl() const { return *impl_; }

 private:
  std::shared_ptr<detail::WriterImpl> impl_;
};

/// Writer of a type known at run time by its TypeSupport (`afford topic pub`); samples are objects
/// of that type (TypeSupport::make_sample).
class AnyPublisher {
 public:
  AnyPublisher() = default;
  explicit AnyPublisher(std::shared_ptr<detail::WriterImpl> impl) : impl_(std::move(impl)) {}
  bool publish(const void* sample) { return detail::writer_write(*impl_, sample); }
  std::size_t matched_subscriptions() const { return detail::writer_matched(*impl_); }
  bool wait_for_subscriptions(std::size_t n, std::chrono::milliseconds timeout) const {
    return detail::writer_wait_matched(*impl_, n, timeout);
  }
  bool flush(std::chrono::milliseconds timeout) const {
    return detail::writer_wait_acknowledged(*impl_, timeout);
  }

 private:
  std::shared_ptr<detail::WriterImpl> impl_;
};

/// Handle of a subscription; destroying it deletes the DDS reader (no callback runs after that).
class Subscription {
 public:
  Subscription() = default;
  explicit Subscription(std::shared_ptr<detail::ReaderImpl> impl) : impl_(std::move(impl)) {}
  std::size_t matched_publications() const { return detail::reader_matched(*impl_); }
  bool wait_for_publications(std::size_t n, std::chrono::milliseconds timeout) const {
    return detail::reader_wait_matched(*impl_, n, timeout);
  }
  Guid guid() const { return detail::reader_guid(*impl_); }
  explicit operator bool() const { return impl_ != nullptr; }
  void reset() { impl_.reset(); }

 private:
  std::shared_ptr<detail::ReaderImpl> impl_;
};

class Node {
 public:
  struct Options {
    std::string name = "afford";                ///< participant name (the component instance name)
    std::optional<int> domain_id;               ///< default: AFFORD_DOMAIN, else 0
    std::optional<TransportOptions> transport;  ///< default: TransportOptions::from_environment()
  };

  /// Creates the participant; throws DdsError (or std::invalid_argument for a bad environment).
  explicit Node(const Options& options);
  Node() : Node(Options{}) {}
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <Message T>
  Publisher<T> publish(const std::string& topic, const Qos& qos = Qos::sensor()) {
    return Publisher<T>(detail::make_writer(impl_, topic, MessageTraits<T>::support(), qos));
  }

  AnyPublisher publish_any(const std::string& topic, const TypeSupport& type, const Qos& qos) {
    return AnyPublisher(detail::make_writer(impl_, topic, type, qos));
  }

  template <Message T>
  Subscription subscribe(const std::string& topic, std::function<void(const T&)> callback,
                         const Qos& qos = Qos::sensor()) {
    ReaderCallbacks cb;
    cb.on_sample = [f = std::move(callback)](const void* s, const SampleInfo&) {
      f(*static_cast<const T*>(s));
    };
    return subscribe_any(topic, MessageTraits<T>::support(), std::move(cb), qos);
  }

  template <Message T>
  Subscription subscribe(const std::string& topic,
                         std::function<void(const T&, const SampleInfo&)> callback,
                         const Qos& qos = Qos::sensor()) {
    ReaderCallbacks cb;
    cb.on_sample = [f = std::move(callback)](const void* s, const SampleInfo& i) {
      f(*static_cast<const T*>(s), i);
    };
    return subscribe_any(topic, MessageTraits<T>::support(), std::move(cb), qos);
  }

  /// Subscription to a topic of a type known only at run time (tools), with every callback.
  Subscription subscribe_any(const std::string& topic, const TypeSupport& type,
                             ReaderCallbacks callbacks, const Qos& qos) {
    return Subscription(detail::make_reader(impl_, topic, type, qos, std::move(callbacks)));
  }

  /// Endpoints of other participants discovered so far (and not yet gone).
  std::vector<EndpointInfo> endpoints() const;
  /// Waits until pred(endpoints()) holds; false on timeout.
  bool wait_for_endpoints(const std::function<bool(const std::vector<EndpointInfo>&)>& pred,
                          std::chrono::milliseconds timeout) const;
  /// Names of the other participants discovered so far (their component names).
  std::vector<std::string> participants() const;

  int domain_id() const;
  const std::string& name() const;
  Guid guid() const;
  const std::shared_ptr<detail::NodeImpl>& impl() const { return impl_; }

 private:
  std::shared_ptr<detail::NodeImpl> impl_;
};

/// Current system time as the IDL Time's (sec, nanosec).
struct Stamp {
  int32_t sec;
  uint32_t nanosec;
};
Stamp now_stamp();

std::string guid_to_string(const Guid& guid);

}  // namespace afford
