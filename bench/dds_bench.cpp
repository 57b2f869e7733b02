// Transport benchmark between two processes: round-trip latency (64 B, 1 MiB) and throughput of
// 640x480 RGB point clouds (4.6 MB), over shared memory and over UDP loopback, through afford's
// runtime and through raw Fast DDS with the same transport and QoS settings, in one run.
//
//   dds_bench [--rounds N] [--clouds N]          # the whole table (docs/performance.md)
//   dds_bench --role pong|send ...               # the child side (started by the parent)
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <afford/msg/benchPubSubTypes.h>
#include <afford/msg/sensorsPubSubTypes.h>
#include <afford/core/node.hpp>
#include <afford/msg/bench_traits.hpp>
#include <afford/msg/sensors_traits.hpp>

extern char** environ;

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using afford::bench::Payload;
using afford::msg::PointCloud;

constexpr uint32_t kCloudW = 640, kCloudH = 480;  // a VGA RGB-D frame
constexpr std::size_t kCheckStride = 4099;        // sparse content check: every 4099th value

afford::TransportOptions transport(const std::string& t) {
  afford::TransportOptions o;  // afford's defaults: the same figures go to raw Fast DDS below
  o.shm = t == "shm";
  o.udp = t == "udp";
  return o;
}

// Both APIs implement this: send one way, receive the other way.
template <class T>
class Link {
 public:
  using Callback = std::function<void(const T&)>;
  virtual ~Link() = default;
  virtual bool send(const T& s) = 0;
  virtual bool wait_matched(std::chrono::milliseconds t) = 0;
  virtual void flush() = 0;
};

afford::Qos bench_qos(bool keep_all) {
  return keep_all ? afford::Qos::events(8) : afford::Qos::reliable_stream(8);
}

template <class T>
class AffordLink final : public Link<T> {
 public:
  AffordLink(const std::string& tr, const std::string& out, const std::string& in, bool keep_all,
             typename Link<T>::Callback cb) {
    afford::Node::Options o;
    o.name = "bench";
    o.transport = transport(tr);
    node_ = std::make_unique<afford::Node>(o);
    if (cb) sub_ = node_->subscribe<T>(in, std::move(cb), bench_qos(keep_all));
    pub_ = node_->publish<T>(out, bench_qos(keep_all));
  }
  bool send(const T& s) override { return pub_.publish(s); }
  bool wait_matched(std::chrono::milliseconds t) override {
    return pub_.wait_for_subscriptions(1, t) && (!sub_ || sub_.wait_for_publications(1, t));
  }
  void flush() override { pub_.flush(std::chrono::milliseconds(10000)); }

 private:
  std::unique_ptr<afford::Node> node_;
  afford::Subscription sub_;
  afford::Publisher<T> pub_;
};

// Raw Fast DDS, written as its examples do, with the same transports, buffers and QoS.
template <class T, class PST>
class RawLink final : public Link<T>, fdds::DataReaderListener, fdds::DataWriterListener {
 public:
  RawLink(const std::string& tr, const std::string& out, const std::string& in, bool keep_all,
          typename Link<T>::Callback cb)
      : cb_(std::move(cb)), keep_all_(keep_all) {
    const auto t = transport(tr);
    fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
    pq.transport().use_builtin_transports = false;
    if (t.shm) {
      auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
      shm->segment_size(t.shm_segment_bytes);
      pq.transport().user_transports.push_back(shm);
    } else {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList = {"127.0.0.1"};
      udp->sendBufferSize = udp->receiveBufferSize = t.udp_buffer_bytes;
      pq.transport().user_transports.push_back(udp);
      pq.transport().send_socket_buffer_size = pq.transport().listen_socket_buffer_size =
          t.udp_buffer_bytes;
    }
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        afford::domain_id_from_environment(), pq);
    fdds::TypeSupport type(new PST());
    type.register_type(participant_);
    pub_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    auto* tout = participant_->create_topic(out, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    set(wq.reliability(), wq.history(), wq.resource_limits());
    wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
    wq.data_sharing().off();
    writer_ = pub_->create_datawriter(tout, wq, this);
    if (cb_) {
      auto* tin = participant_->create_topic(in, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
      fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
      set(rq.reliability(), rq.history(), rq.resource_limits());
      rq.data_sharing().off();
      reader_ = sub_->create_datareader(tin, rq, this);
    }
  }
  ~RawLink() override {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool send(const T& s) override {
    for (int i = 0; i < (keep_all_ ? 5 : 1); ++i) {
      if (writer_->write(const_cast<T*>(&s))) return true;
    }
    return false;
  }
  bool wait_matched(std::chrono::milliseconds t) override {
    std::unique_lock l(m_);
    return cv_.wait_for(l, t, [&] { return w_matched_ > 0 && (!cb_ || r_matched_ > 0); });
  }
  void flush() override {
    writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) cb_(sample_);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    std::lock_guard l(m_);
    r_matched_ = s.current_count;
    cv_.notify_all();
  }
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    std::lock_guard l(m_);
    w_matched_ = s.current_count;
    cv_.notify_all();
  }

 private:
  void set(fdds::ReliabilityQosPolicy& rel, fdds::HistoryQosPolicy& h,
           fdds::ResourceLimitsQosPolicy& r) {
    rel.kind = fdds::RELIABLE_RELIABILITY_QOS;
    if (keep_all_) {
      h.kind = fdds::KEEP_ALL_HISTORY_QOS;
      r.max_samples = r.max_samples_per_instance = 8;
    } else {
      h.kind = fdds::KEEP_LAST_HISTORY_QOS;
      h.depth = 8;
    }
  }
  typename Link<T>::Callback cb_;
  bool keep_all_;
  T sample_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* pub_ = nullptr;
  fdds::Subscriber* sub_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  std::mutex m_;
  std::condition_variable cv_;
  int w_matched_ = 0, r_matched_ = 0;
};

template <class T, class PST>
std::unique_ptr<Link<T>> make_link(const std::string& api, const std::string& tr,
                                   const std::string& out, const std::string& in, bool keep_all,
                                   typename Link<T>::Callback cb) {
  if (api == "raw") return std::make_unique<RawLink<T, PST>>(tr, out, in, keep_all, std::move(cb));
  return std::make_unique<AffordLink<T>>(tr, out, in, keep_all, std::move(cb));
}

std::atomic<bool> g_term{false};

// ---- child roles ----
int run_pong(const std::string& api, const std::string& tr) {
  std::unique_ptr<Link<Payload>> link;
  link = make_link<Payload, afford::bench::PayloadPubSubType>(
      api, tr, "bench/pong", "bench/ping", false, [&](const Payload& p) { link->send(p); });
  while (!g_term)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // until the parent ends it
  return 0;
}

void fill_cloud(PointCloud& c, uint64_t seq) {
  c.header().seq(seq);
  for (std::size_t i = 0; i < c.points().size(); i += kCheckStride)
    c.points()[i] = static_cast<float>(seq + i);
  for (std::size_t i = 0; i < c.colors().size(); i += kCheckStride)
    c.colors()[i] = static_cast<uint8_t>(seq + i);
}

bool check_cloud(const PointCloud& c) {
  const uint64_t seq = c.header().seq();
  if (c.points().size() != kCloudW * kCloudH * 3 || c.colors().size() != kCloudW * kCloudH * 3)
    return false;
  for (std::size_t i = 0; i < c.points().size(); i += kCheckStride) {
    if (c.points()[i] != static_cast<float>(seq + i)) return false;
  }
  for (std::size_t i = 0; i < c.colors().size(); i += kCheckStride) {
    if (c.colors()[i] != static_cast<uint8_t>(seq + i)) return false;
  }
  return true;
}

int run_send(const std::string& api, const std::string& tr, int count) {
  auto link = make_link<PointCloud, afford::msg::PointCloudPubSubType>(api, tr, "bench/cloud", "",
                                                                       true, {});
  if (!link->wait_matched(std::chrono::seconds(20))) return 2;
  PointCloud c;
  c.width(kCloudW);
  c.height(kCloudH);
  c.points().assign(kCloudW * kCloudH * 3, 0.f);
  c.colors().assign(kCloudW * kCloudH * 3, 0);
  for (int i = 0; i < count && !g_term; ++i) {
    fill_cloud(c, static_cast<uint64_t>(i));
    while (!link->send(c) && !g_term) {
    }
  }
  link->flush();
  while (!g_term) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

// ---- parent ----
pid_t spawn_child(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  static std::string self = "/proc/self/exe";
  argv.push_back(self.data());
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot start the child process");
  }
  return pid;
}

void end_child(pid_t pid) {
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
}

struct Latency {
  double median_us = 0, p99_us = 0;
  int lost = 0;
};

Latency ping(const std::string& api, const std::string& tr, std::size_t bytes, int rounds) {
  const pid_t child = spawn_child({"--role", "pong", "--api", api, "--transport", tr});
  std::mutex m;
  std::condition_variable cv;
  uint64_t got = UINT64_MAX;
  auto link = make_link<Payload, afford::bench::PayloadPubSubType>(
      api, tr, "bench/ping", "bench/pong", false, [&](const Payload& p) {
        std::lock_guard l(m);
        got = p.seq();
        cv.notify_all();
      });
  Latency out;
  if (!link->wait_matched(std::chrono::seconds(20))) {
    end_child(child);
    out.lost = rounds;
    return out;
  }
  std::this_thread::sleep_for(
      std::chrono::milliseconds(300));  // let the pong side match its writer too
  Payload p;
  p.data().assign(bytes, 0x5a);
  std::vector<double> us;
  const int warmup = rounds / 10;
  for (int i = 0; i < rounds + warmup; ++i) {
    p.seq(static_cast<uint64_t>(i));
    const auto t0 = Clock::now();
    link->send(p);
    std::unique_lock l(m);
    if (!cv.wait_for(l, std::chrono::seconds(2), [&] { return got == static_cast<uint64_t>(i); })) {
      ++out.lost;
      continue;
    }
    if (i >= warmup)
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  link.reset();
  end_child(child);
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    out.median_us = us[us.size() / 2];
    out.p99_us = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  }
  return out;
}

struct Throughput {
  double clouds_per_s = 0;
  int received = 0, lost = 0, corrupted = 0;
};

Throughput clouds(const std::string& api, const std::string& tr, int count) {
  std::mutex m;
  std::condition_variable cv;
  Throughput out;
  int64_t next = 0;
  Clock::time_point first, last;
  auto link = make_link<PointCloud, afford::msg::PointCloudPubSubType>(
      api, tr, "bench/unused", "bench/cloud", true, [&](const PointCloud& c) {
        const auto now = Clock::now();
        std::lock_guard l(m);
        if (out.received == 0) first = now;
        last = now;
        ++out.received;
        const auto seq = static_cast<int64_t>(c.header().seq());
        if (seq > next) out.lost += static_cast<int>(seq - next);
        next = seq + 1;
        if (!check_cloud(c)) ++out.corrupted;
        cv.notify_all();
      });
  const pid_t child = spawn_child(
      {"--role", "send", "--api", api, "--transport", tr, "--clouds", std::to_string(count)});
  {
    std::unique_lock l(m);
    cv.wait_for(l, std::chrono::seconds(120), [&] { return next >= count; });
  }
  end_child(child);
  link.reset();
  out.lost += static_cast<int>(count - next);
  if (out.received > 1) {
    out.clouds_per_s = (out.received - 1) / std::chrono::duration<double>(last - first).count();
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"afford transport benchmark (two processes)"};
  std::string role, api = "afford", tr = "shm";
  int rounds = 2000, count = 500, repeat = 3;
  app.add_option("--role", role, "internal: pong or send (child side)");
  app.add_option("--api", api, "internal: afford or raw");
  app.add_option("--transport", tr, "internal: shm or udp");
  app.add_option("--rounds", rounds, "round trips per latency case")->capture_default_str();
  app.add_option("--clouds", count, "point clouds per throughput case")->capture_default_str();
  app.add_option("--repeat", repeat, "runs of every case (the median is shown)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  signal(SIGTERM, [](int) { g_term = true; });
  if (role == "pong") return run_pong(api, tr);
  if (role == "send") return run_send(api, tr, count);

  if (std::getenv("AFFORD_DOMAIN") == nullptr) setenv("AFFORD_DOMAIN", "91", 1);
  // The machine is shared and noisy: every case runs `repeat` times, raw and afford interleaved
  // (order swapped every repeat), and the table shows the median over the repeats.
  const auto med = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  std::printf(
      "| transport | case | raw Fast DDS | afford runtime | afford / raw "
      "|\n|---|---|---|---|---|\n");
  for (const std::string t : {"shm", "udp"}) {
    for (const std::size_t bytes : {std::size_t{64}, std::size_t{1} << 20}) {
      const int n = bytes > 1000 ? rounds / 4 : rounds;
      std::vector<double> rm, rp, am, ap;
      int lost = 0;
      for (int r = 0; r < repeat; ++r) {
        for (int k = 0; k < 2; ++k) {
          const bool raw_now = (k == 0) == (r % 2 == 0);
          const auto res = ping(raw_now ? "raw" : "afford", t, bytes, n);
          (raw_now ? rm : am).push_back(res.median_us);
          (raw_now ? rp : ap).push_back(res.p99_us);
          lost += res.lost;
        }
      }
      const char* label = bytes > 1000 ? "1 MiB round trip" : "64 B round trip";
      std::printf("| %s | %s, median | %.0f µs | %.0f µs | %.2f |\n", t.c_str(), label, med(rm),
                  med(am), med(am) / med(rm));
      std::printf("| %s | %s, p99 | %.0f µs | %.0f µs | %.2f |\n", t.c_str(), label, med(rp),
                  med(ap), med(ap) / med(rp));
      if (lost) std::printf("| %s | %s, replies lost | %d in all | | |\n", t.c_str(), label, lost);
      std::fflush(stdout);
    }
    std::vector<double> rr, ar;
    int lost[2] = {0, 0}, corrupted[2] = {0, 0};
    for (int r = 0; r < repeat; ++r) {
      for (int k = 0; k < 2; ++k) {
        const bool raw_now = (k == 0) == (r % 2 == 0);
        const auto res = clouds(raw_now ? "raw" : "afford", t, count);
        (raw_now ? rr : ar).push_back(res.clouds_per_s);
        lost[raw_now ? 0 : 1] += res.lost;
        corrupted[raw_now ? 0 : 1] += res.corrupted;
      }
    }
    std::printf(
        "| %s | 4.6 MB clouds/s (lost, corrupted) | %.0f (%d, %d) | %.0f (%d, %d) | %.2f |\n",
        t.c_str(), med(rr), lost[0], corrupted[0], med(ar), lost[1], corrupted[1],
        med(ar) / med(rr));
    std::fflush(stdout);
  }
  return 0;
}
