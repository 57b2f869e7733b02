#pragma once
// Request/reply services over DDS. A service NAME is the topics NAME/request and NAME/reply (both
// reliable, keep-all within a bound). Request types start with `afford::rpc::RequestHeader rpc`,
// reply types with `afford::rpc::ReplyHeader rpc` (idl/afford/msg/rpc.idl); the runtime fills them.
// The client id in the header is the GUID of the client's reply reader, so a server can check that
// its reply will reach the client before sending it, and clients drop replies meant for others.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <afford/core/log.hpp>
#include <afford/core/node.hpp>
#include <afford/msg/rpc_traits.hpp>

namespace afford {

template <class T>
concept ServiceRequest = Message<T> && requires(T r) {
  { r.rpc() } -> std::same_as<rpc::RequestHeader&>;
};
template <class T>
concept ServiceReply = Message<T> && requires(T r) {
  { r.rpc() } -> std::same_as<rpc::ReplyHeader&>;
};

/// Thrown by a handler for a request it cannot accept: the client gets CallStatus::bad_request.
class BadRequest : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CallStatus {
  ok,
  no_server,     ///< no server matched within the timeout
  timeout,       ///< a server is there but no reply came in time
  server_error,  ///< the handler failed (error says why)
  bad_request,   ///< the handler refused the request (error says why)
};
const char* to_string(CallStatus s);

template <class Rep>
struct CallResult {
  CallStatus status = CallStatus::timeout;
  std::string error;  ///< empty when ok
  Rep reply{};
  bool ok() const { return status == CallStatus::ok; }
};

struct ServiceOptions {
  int threads = 1;                 ///< handler threads; > 1 needs a thread-safe handler
  std::size_t queue_limit = 1000;  ///< requests waiting beyond this are answered with an error
  /// How long the server waits for its reply writer to discover a new client's reader.
  std::chrono::milliseconds reply_match_timeout{2000};
};

inline std::string service_request_topic(const std::string& name) {
  return name + "/request";
}
inline std::string service_reply_topic(const std::string& name) {
  return name + "/reply";
}

template <ServiceRequest Req, ServiceReply Rep>
class ServiceServer {
 public:
  using Handler = std::function<Rep(const Req&)>;

  ServiceServer(Node& node, const std::string& name, Handler handler, ServiceOptions options = {})
      : state_(std::make_shared<State>()) {
    state_->name = name;
    state_->handler = std::move(handler);
    state_->options = options;
    state_->replies = node.publish<Rep>(service_reply_topic(name), Qos::events());
    requests_ = node.subscribe<Req>(
        service_request_topic(name),
        [s = state_](const Req& req) {
          std::unique_lock lock(s->mutex);
          if (s->queue.size() >= s->options.queue_limit) {
            lock.unlock();
            s->reply_error(req, rpc::REPLY_ERROR, "server queue is full");
            return;
          }
          s->queue.push_back(req);
          lock.unlock();
          s->cv.notify_one();
        },
        Qos::events());
    for (int i = 0; i < std::max(1, options.threads); ++i) {
      workers_.emplace_back([s = state_] { s->work(); });
    }
  }
  ~ServiceServer() {
    requests_.reset();  // no new requests after this
    {
      std::lock_guard lock(state_->mutex);
      state_->stop = true;
    }
    state_->cv.notify_all();
    for (auto& w : workers_) w.join();
  }
  ServiceServer(const ServiceServer&) = delete;
  ServiceServer& operator=(const ServiceServer&) = delete;

  uint64_t served() const { return state_->served.load(); }
  const std::string& name() const { return state_->name; }

 private:
  struct State {
    std::string name;
    Handler handler;
    ServiceOptions options;
    Publisher<Rep> replies;
    std::mutex mutex;
    std::condition_variable cv;
    std::deque<Req> queue;
    bool stop = false;
    std::atomic<uint64_t> served{0};

    void send(Rep& rep, const Req& req) {
      rep.rpc().client_id(req.rpc().client_id());
      rep.rpc().request_id(req.rpc().request_id());
      const Guid client = req.rpc().client_id();
      // A reply written before our writer knows the client's reader would be lost (volatile).
      const auto deadline = std::chrono::steady_clock::now() + options.reply_match_timeout;
      while (!detail::writer_matched_with(replies.impl(), client) &&
             std::chrono::steady_clock::now() < deadline) {
        replies.wait_for_subscriptions(replies.matched_subscriptions() + 1,
                                       std::chrono::milliseconds(10));
      }
      replies.publish(rep);
    }
    void reply_error(const Req& req, rpc::ReplyStatus status, const std::string& why) {
      Rep rep{};
      rep.rpc().status(status);
      rep.rpc().error_message(why);
      send(rep, req);
    }
    void work() {
      for (;;) {
        std::unique_lock lock(mutex);
        cv.wait(lock, [&] { return stop || !queue.empty(); });
        if (stop) return;
        Req req = std::move(queue.front());
        queue.pop_front();
        lock.unlock();
        Rep rep{};
        try {
          rep = handler(req);
          rep.rpc().status(rpc::REPLY_OK);
          rep.rpc().error_message("");
        } catch (const BadRequest& e) {
          rep = Rep{};
          rep.rpc().status(rpc::REPLY_BAD_REQUEST);
          rep.rpc().error_message(e.what());
        } catch (const std::exception& e) {
          AFFORD_LOG_WARN("service '{}': handler failed: {}", name, e.what());
          rep = Rep{};
          rep.rpc().status(rpc::REPLY_ERROR);
          rep.rpc().error_message(e.what());
        }
        served.fetch_add(1);  // before the reply: a client that has its reply sees it counted
        send(rep, req);
      }
    }
  };
  std::shared_ptr<State> state_;
  Subscription requests_;
  std::vector<std::thread> workers_;
};

template <ServiceRequest Req, ServiceReply Rep>
class ServiceClient {
 public:
  ServiceClient(Node& node, const std::string& name) : state_(std::make_shared<State>()) {
    state_->name = name;
    replies_ = node.subscribe<Rep>(
        service_reply_topic(name), [s = state_](const Rep& rep) { s->on_reply(rep); },
        Qos::events());
    state_->client_id = replies_.guid();
    requests_ = node.publish<Req>(service_request_topic(name), Qos::events());
  }
  ~ServiceClient() {
    replies_.reset();
    std::lock_guard lock(state_->mutex);
    for (auto& [id, p] : state_->pending) {
      p.set_value(CallResult<Rep>{CallStatus::timeout, "client destroyed", Rep{}});
    }
  }
  ServiceClient(const ServiceClient&) = delete;
  ServiceClient& operator=(const ServiceClient&) = delete;

  /// Waits until a server's request reader and reply writer are both matched.
  bool wait_for_server(std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!requests_.wait_for_subscriptions(1, timeout)) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    return replies_.wait_for_publications(1, std::max(left, std::chrono::milliseconds(0)));
  }
  bool server_available() const {
    return requests_.matched_subscriptions() > 0 && replies_.matched_publications() > 0;
  }

  /// Sends a request and waits for its reply. Thread-safe: calls from many threads run
  /// concurrently.
  CallResult<Rep> call(Req request, std::chrono::milliseconds timeout) {
    const auto start = std::chrono::steady_clock::now();
    if (!server_available() && !wait_for_server(timeout)) {
      return {CallStatus::no_server,
              "no server for service '" + state_->name + "' was matched within " +
                  std::to_string(timeout.count()) + " ms",
              Rep{}};
    }
    uint64_t id = 0;
    auto future = send(std::move(request), id);
    const auto left = timeout - (std::chrono::steady_clock::now() - start);
    if (future.wait_for(std::max(left, decltype(left)::zero())) == std::future_status::ready) {
      return future.get();
    }
    {
      std::lock_guard lock(state_->mutex);
      if (state_->pending.erase(id) == 0) return future.get();  // arrived meanwhile
    }
    return {CallStatus::timeout,
            "service '" + state_->name + "' did not reply within " +
                std::to_string(timeout.count()) + " ms",
            Rep{}};
  }

  /// Sends a request now (no_server at once when none is matched). The future is fulfilled by the
  /// reply; abandon() it to stop waiting.
  std::future<CallResult<Rep>> call_async(Req request, uint64_t& request_id) {
    if (!server_available()) {
      std::promise<CallResult<Rep>> p;
      p.set_value({CallStatus::no_server, "no server for service '" + state_->name + "'", Rep{}});
      request_id = 0;
      return p.get_future();
    }
    return send(std::move(request), request_id);
  }
  void abandon(uint64_t request_id) {
    std::lock_guard lock(state_->mutex);
    state_->pending.erase(request_id);
  }
  const std::string& name() const { return state_->name; }

 private:
  struct State {
    std::string name;
    Guid client_id{};
    std::mutex mutex;
    uint64_t next_id = 1;
    std::map<uint64_t, std::promise<CallResult<Rep>>> pending;

    void on_reply(const Rep& rep) {
      if (rep.rpc().client_id() != client_id) return;  // another client's reply
      std::lock_guard lock(mutex);
      auto it = pending.find(rep.rpc().request_id());
      if (it == pending.end()) return;  // timed out already
      CallResult<Rep> r;
      switch (rep.rpc().status()) {
        case rpc::REPLY_OK:
          r.status = CallStatus::ok;
          break;
        case rpc::REPLY_BAD_REQUEST:
          r.status = CallStatus::bad_request;
          break;
        default:
          r.status = CallStatus::server_error;
          break;
      }
      r.error = rep.rpc().error_message();
      r.reply = rep;
      it->second.set_value(std::move(r));
      pending.erase(it);
    }
  };

  std::future<CallResult<Rep>> send(Req request, uint64_t& id) {
    std::future<CallResult<Rep>> future;
    {
      std::lock_guard lock(state_->mutex);
      id = state_->next_id++;
      future = state_->pending[id].get_future();
    }
    request.rpc().client_id(state_->client_id);
    request.rpc().request_id(id);
    if (!requests_.publish(request)) {
      std::lock_guard lock(state_->mutex);
      auto it = state_->pending.find(id);
      if (it != state_->pending.end()) {
        it->second.set_value({CallStatus::timeout, "DDS refused the request", Rep{}});
        state_->pending.erase(it);
      }
    }
    return future;
  }

  std::shared_ptr<State> state_;
  Subscription replies_;
  Publisher<Req> requests_;
};

}  // namespace afford
