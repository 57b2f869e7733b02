// The runtime over real Fast DDS, within one process: typed pub/sub, large samples, transient-local
// state for late joiners, request/reply services.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include <afford/core/node.hpp>
#include <afford/core/service.hpp>
#include <afford/msg/examples_traits.hpp>
#include <afford/msg/sensors_traits.hpp>
#include <afford/msg/system_traits.hpp>

namespace {

using namespace std::chrono_literals;
using afford::examples::StatsReply;
using afford::examples::StatsRequest;

// Collects samples delivered on a DDS thread.
template <class T>
struct Inbox {
  std::mutex m;
  std::condition_variable cv;
  std::vector<T> items;
  void push(const T& t) {
    {
      std::lock_guard l(m);
      items.push_back(t);
    }
    cv.notify_all();
  }
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock l(m);
    return cv.wait_for(l, timeout, [&] { return items.size() >= n; });
  }
};

afford::Node::Options opts(const std::string& name) {
  afford::Node::Options o;
  o.name = name;
  return o;
}

TEST(Node, LargePointCloudArrivesIntact) {
  afford::Node a(opts("a")), b(opts("b"));
  Inbox<afford::msg::PointCloud> inbox;
  auto sub = b.subscribe<afford::msg::PointCloud>(
      "test/cloud", [&](const afford::msg::PointCloud& c) { inbox.push(c); },
      afford::Qos::reliable_stream());
  auto pub = a.publish<afford::msg::PointCloud>("test/cloud", afford::Qos::reliable_stream());
  ASSERT_TRUE(pub.wait_for_subscriptions(1, 10s));
  afford::msg::PointCloud c;
  c.width(640);
  c.height(480);
  c.points().resize(640 * 480 * 3);
  c.colors().resize(640 * 480 * 3);
  for (std::size_t i = 0; i < c.points().size(); ++i) c.points()[i] = static_cast<float>(i) * 0.25f;
  for (std::size_t i = 0; i < c.colors().size(); ++i) c.colors()[i] = static_cast<uint8_t>(i * 7);
  for (uint64_t s = 0; s < 3; ++s) {
    c.header().seq(s);
    ASSERT_TRUE(pub.publish(c));
  }
  ASSERT_TRUE(inbox.wait_for(3, 10s));
  for (uint64_t s = 0; s < 3; ++s) {
    const auto& r = inbox.items[s];
    EXPECT_EQ(r.header().seq(), s);
    EXPECT_EQ(r.width(), 640u);
    ASSERT_EQ(r.points().size(), c.points().size());
    EXPECT_EQ(r.points(), c.points());
    EXPECT_EQ(r.colors(), c.colors());
  }
}

TEST(Node, LateJoinerGetsTransientLocalStatePerInstance) {
  afford::Node a(opts("writer"));
  auto pub = a.publish<afford::msg::ComponentStatus>("test/state", afford::Qos::state());
  for (const char* name : {"cam", "ik", "cam"}) {
    afford::msg::ComponentStatus s;
    s.name(name);
    s.pid(std::string(name) == "cam" ? 2 : 1);
    pub.publish(s);
  }
  // The reader is created after the writes: keep-last 1 per instance gives the newest per key.
  afford::Node b(opts("late"));
  Inbox<afford::msg::ComponentStatus> inbox;
  auto sub = b.subscribe<afford::msg::ComponentStatus>(
      "test/state", [&](const afford::msg::ComponentStatus& s) { inbox.push(s); },
      afford::Qos::state());
  ASSERT_TRUE(inbox.wait_for(2, 10s));
  std::lock_guard l(inbox.m);  // the history arrives in one batch: a stale third would be here too
  ASSERT_EQ(inbox.items.size(), 2u);
  for (const auto& s : inbox.items) EXPECT_EQ(s.pid(), s.name() == "cam" ? 2 : 1);
}

TEST(Node, TopicTypeClashIsAClearError) {
  afford::Node a(opts("a"));
  auto p = a.publish<afford::msg::PointCloud>("test/clash");
  try {
    a.publish<afford::msg::Imu>("test/clash");
    FAIL();
  } catch (const afford::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("afford::msg::PointCloud"), std::string::npos) << e.what();
  }
}

StatsReply handle(const StatsRequest& r) {
  if (r.fail()) throw std::runtime_error("asked to fail");
  if (r.note() == "bad") throw afford::BadRequest("note must not be 'bad'");
  if (r.delay_ms() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(r.delay_ms()));
  StatsReply rep;
  rep.note(r.note());
  rep.received(r.note().size());
  return rep;
}

TEST(Service, RoundTripErrorsAndBadRequests) {
  afford::Node s(opts("server")), c(opts("client"));
  afford::ServiceServer<StatsRequest, StatsReply> server(s, "test/svc", handle);
  afford::ServiceClient<StatsRequest, StatsReply> client(c, "test/svc");
  ASSERT_TRUE(client.wait_for_server(10s));
  StatsRequest req;
  req.note("hello");
  auto r = client.call(req, 5s);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.reply.note(), "hello");
  EXPECT_EQ(r.reply.received(), 5u);
  req.fail(true);
  r = client.call(req, 5s);
  EXPECT_EQ(r.status, afford::CallStatus::server_error);
  EXPECT_EQ(r.error, "asked to fail");
  req.fail(false);
  req.note("bad");
  r = client.call(req, 5s);
  EXPECT_EQ(r.status, afford::CallStatus::bad_request);
  EXPECT_NE(r.error.find("must not be"), std::string::npos);
}

TEST(Service, NoServerIsReportedWithinTheTimeout) {
  afford::Node c(opts("client"));
  afford::ServiceClient<StatsRequest, StatsReply> client(c, "test/nobody");
  const auto t0 = std::chrono::steady_clock::now();
  auto r = client.call(StatsRequest{}, 300ms);
  const auto dt = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(r.status, afford::CallStatus::no_server);
  EXPECT_NE(r.error.find("test/nobody"), std::string::npos) << r.error;
  EXPECT_LT(dt, 2s);
  uint64_t id = 0;
  auto f = client.call_async(StatsRequest{}, id);
  EXPECT_EQ(f.get().status, afford::CallStatus::no_server);
}

TEST(Service, SlowReplyTimesOut) {
  afford::Node s(opts("server")), c(opts("client"));
  afford::ServiceServer<StatsRequest, StatsReply> server(s, "test/slow", handle);
  afford::ServiceClient<StatsRequest, StatsReply> client(c, "test/slow");
  ASSERT_TRUE(client.wait_for_server(10s));
  StatsRequest req;
  req.delay_ms(1500);
  auto r = client.call(req, 200ms);
  EXPECT_EQ(r.status, afford::CallStatus::timeout);
  // The server is still there: the next call works.
  req.delay_ms(0);
  req.note("after");
  r = client.call(req, 5s);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.reply.note(), "after");
}

TEST(Service, ManyConcurrentRequestsFromManyClients) {
  afford::Node s(opts("server"));
  afford::ServiceServer<StatsRequest, StatsReply> server(s, "test/many", handle,
                                                         afford::ServiceOptions{.threads = 2});
  constexpr int kClients = 3, kThreads = 4, kCalls = 25;
  std::vector<std::unique_ptr<afford::Node>> nodes;
  std::vector<std::unique_ptr<afford::ServiceClient<StatsRequest, StatsReply>>> clients;
  for (int i = 0; i < kClients; ++i) {
    nodes.push_back(std::make_unique<afford::Node>(opts("client" + std::to_string(i))));
    clients.push_back(std::make_unique<afford::ServiceClient<StatsRequest, StatsReply>>(
        *nodes.back(), "test/many"));
  }
  for (auto& c : clients) ASSERT_TRUE(c->wait_for_server(10s));
  std::atomic<int> ok{0}, wrong{0};
  std::vector<std::thread> threads;
  for (int ci = 0; ci < kClients; ++ci) {
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, ci, t] {
        for (int k = 0; k < kCalls; ++k) {
          StatsRequest req;
          const std::string note =
              fmt::format("c{}-t{}-{}", ci, t, std::string(static_cast<std::size_t>(k), 'x'));
          req.note(note);
          auto r = clients[static_cast<std::size_t>(ci)]->call(req, 10s);
          if (r.ok() && r.reply.note() == note && r.reply.received() == note.size()) {
            ++ok;
          } else {
            ++wrong;
          }
        }
      });
    }
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), kClients * kThreads * kCalls);
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(server.served(), static_cast<uint64_t>(kClients * kThreads * kCalls));
}

}  // namespace
