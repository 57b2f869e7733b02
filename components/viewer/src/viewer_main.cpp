// afford-viewer: the system as Foxglove (or Lichtblick) sees it. Every topic of the project's
// types on the domain becomes a Foxglove WebSocket channel (schema: the type's self-contained IDL,
// encoding omgidl; messages: the samples' CDR bytes), and some also a derived channel in one of
// Foxglove's 3D schemas; each is read from DDS only while a client watches it.
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <set>

#include <fmt/format.h>

#include <afford/core/component.hpp>
#include <afford/core/data_dir.hpp>
#include <afford/core/files.hpp>
#include <afford/core/log.hpp>
#include <afford/core/type_registry.hpp>
#include <afford/msg/affordances_traits.hpp>
#include <afford/msg/perception_traits.hpp>
#include <afford/msg/reachability_traits.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/sensors_traits.hpp>
#include <afford/robot/description.hpp>
#include <afford/viewer/bridge.hpp>
#include <afford/viewer/foxglove_cdr.hpp>
#include <afford/viewer/reachability_page.hpp>
#include <afford/viewer/robot_frames.hpp>
#include <afford/viewer/robot_page.hpp>
#include <afford/viewer/scenes.hpp>
#include <afford/viewer/ws_server.hpp>

namespace {

namespace vw = afford::viewer;
// How often the channels follow DDS discovery: a topic appears in a client within this.
constexpr std::chrono::milliseconds kDiscoveryPeriod{500};

// A channel the viewer makes from another topic's samples, in one of Foxglove's 3D schemas.
struct Derived {
  const char* suffix;       // its topic: the source's topic and this
  const char* source_type;  // the source topic's IDL type
  const vw::FoxgloveSchema& (*schema)();
  std::function<std::string(const void* sample)> convert;
};

template <class T>
const char* type_name() {
  return afford::MessageTraits<T>::kTypeName;
}

// robot_frames: the robot's links for Foxglove's URDF layer (nullptr: the stance only).
std::vector<Derived> derived_channels(std::shared_ptr<vw::RobotFrames> robot_frames) {
  using afford::msg::AffordanceHypotheses, afford::msg::PointCloud, afford::msg::Primitives,
      afford::msg::RobotState;
  auto robot_tf = [robot_frames](const void* s) {
    const auto& state = *static_cast<const RobotState*>(s);
    return robot_frames ? robot_frames->transforms_cdr(state) : vw::frame_transforms_cdr(state);
  };
  return {
      {"/scene", type_name<Primitives>(), &vw::scene_update_schema,
       [](const void* s) { return vw::scene_update_json(*static_cast<const Primitives*>(s)); }},
      {"/scene", type_name<AffordanceHypotheses>(), &vw::scene_update_schema,
       [](const void* s) {
         return vw::scene_update_json(*static_cast<const AffordanceHypotheses*>(s));
       }},
      {"/tf", type_name<Primitives>(), &vw::frame_transforms_schema,
       [](const void* s) { return vw::frame_transforms_cdr(*static_cast<const Primitives*>(s)); }},
      {"/tf", type_name<RobotState>(), &vw::frame_transforms_schema, robot_tf},
      {"/pointcloud", type_name<PointCloud>(), &vw::point_cloud_schema,
       [](const void* s) { return vw::point_cloud_cdr(*static_cast<const PointCloud*>(s)); }}};
}

// A derived channel's topic and how its messages are made.
using DerivedOf = std::vector<std::pair<std::string, const Derived*>>;

class Viewer final : public afford::Component, public vw::ClientSink {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    vw::ServerOptions o;
    o.address = p.declare<std::string>("address", o.address,
                                       "listen address (0.0.0.0: every interface, for other PCs)");
    o.port = static_cast<uint16_t>(
        p.declare<int>("port", o.port, "HTTP and WebSocket port (0: any free one, logged)",
                       {.min = 0, .max = 65535}));
    o.web_root = p.declare<std::string>("web_root", default_web_root(),
                                        "folder of the web page's files (empty: none)");
    const auto robot =
        p.declare<std::string>("robot", afford::robot::bundled_robot_path(),
                               "robot description YAML the page draws (empty: no robot)");
    o.max_queued_frames = static_cast<std::size_t>(p.declare<int>(
        "client_queue_frames", static_cast<int>(o.max_queued_frames),
        "messages waiting per client before its oldest are dropped", {.min = 1, .max = 10000}));
    const auto exclude =
        p.declare<std::string>("exclude", "", "topics not offered (ECMAScript regex; empty: none)",
                               {.custom = [](const std::string& r) { return regex_error(r); }});
    if (!exclude.empty()) exclude_ = std::regex(exclude);
    afford::register_afford_msgs(registry_);
    bridge_ = std::make_unique<vw::Bridge>(*this, "afford-viewer " + ctx.name(),
                                           std::to_string(afford::now_stamp().sec));
    bridge_->set_on_wanted_changed([this] { wake(); });
    auto h = handlers();
    reachability_ = std::make_unique<vw::ReachabilityPages>(p.declare<std::vector<std::string>>(
        "maps", {}, "reachability map files the page may show (besides afford/reachability/maps)"));
    h.dynamic = [this](const std::string& path, const std::string& query) {
      return reachability_->page(path, query);
    };
    maps_sub_ = ctx.node().subscribe<afford::msg::ReachabilityMapInfo>(
        "afford/reachability/maps",
        [this](const afford::msg::ReachabilityMapInfo& m) { reachability_->announced(m.file()); },
        afford::Qos::state());
    std::shared_ptr<vw::RobotFrames> frames;
    if (!robot.empty()) frames = add_robot(robot, h.pages);
    derived_defs_ = derived_channels(frames);
    if (o.web_root.empty())
      AFFORD_LOG_WARN(
          "no web page to serve (web_root empty: run scripts/install-deps.sh, which "
          "builds components/viewer/web/dist); Foxglove can still connect");
    const auto if_busy = p.declare<std::string>(
        "port_if_busy", "fail",
        "when the port is taken: fail (exit 69) or any (a free port instead, logged)",
        {.one_of = {"fail", "any"}});
    server_ = listen(o, std::move(h), if_busy == "any");
    server_->start();
    AFFORD_LOG_INFO(
        "serving http://{}:{}/ (Foxglove: open a Foxglove WebSocket connection to "
        "ws://{}:{})",
        o.address, server_->port(), o.address, server_->port());
  }

  void run(afford::ComponentContext& ctx) override {
    while (!ctx.stop_requested()) {
      bridge_->offer(channels_on(ctx.node()));
      follow_wanted(ctx.node());
      std::unique_lock lock(mutex_);
      cv_.wait_for(lock, kDiscoveryPeriod, [&] { return woken_ || ctx.stop_requested(); });
      woken_ = false;
    }
  }

  void shutdown(afford::ComponentContext&) override {
    readers_.clear();  // no sample reaches the bridge after this
    for (const auto& [client, c] : server_->counters())
      AFFORD_LOG_INFO("client {}: {} messages sent, {} dropped (it read too slowly)", client,
                      c.data_sent, c.data_dropped);
    server_.reset();
  }

  void send_text(vw::ClientId client, std::string text) override {
    server_->send_text(client, std::move(text));
  }
  void send_data(vw::ClientId client, uint32_t subscription, std::string frame) override {
    server_->send_data(client, subscription, std::move(frame));
  }

 private:
  static std::string regex_error(const std::string& r) {
    try {
      (void)std::regex(r);
      return "";
    } catch (const std::regex_error& e) {
      return fmt::format("is not a regex: {}", e.what());
    }
  }

  // The page, as scripts/install-deps.sh builds it into the data folder; "" when it is not built.
  static std::string default_web_root() {
    const auto dir = afford::data_file("components/viewer/web/dist");
    std::error_code ec;
    return std::filesystem::is_regular_file(dir + "/index.html", ec) ? dir : "";
  }

  // The robot the page draws (/robot.json: its URDF and end effectors), its URDF for Foxglove's
  // 3D panel (/robot.urdf), and its links' frames for Foxglove; a bad description fails the start.
  static std::shared_ptr<vw::RobotFrames> add_robot(const std::string& description,
                                                    std::map<std::string, vw::Page>& pages) {
    try {
      auto robot = afford::robot::Robot::load(description);
      const auto urdf = afford::files::read_input(robot.description.urdf_path,
                                                  afford::files::kMaxUrdfBytes, "URDF");
      pages["/robot.json"] = {"application/json", vw::robot_page_json(robot, urdf)};
      pages["/robot.urdf"] = {"application/xml", urdf};
      return std::make_shared<vw::RobotFrames>(std::move(robot));
    } catch (const std::exception& e) {
      throw afford::ParameterError(fmt::format("parameter robot: {}", e.what()));
    }
  }

  // The server on o.port, or (any_if_busy) on a free port when that one is taken.
  static std::unique_ptr<vw::WsServer> listen(vw::ServerOptions o, vw::ServerHandlers h,
                                              bool any_if_busy) {
    try {
      return std::make_unique<vw::WsServer>(o, h);
    } catch (const std::runtime_error& e) {
      if (!any_if_busy || o.port == 0) throw afford::UnavailableError(e.what());
      AFFORD_LOG_WARN("{}: taking a free port instead (port_if_busy: any)", e.what());
    }
    o.port = 0;
    try {
      return std::make_unique<vw::WsServer>(o, std::move(h));
    } catch (const std::runtime_error& e) {
      throw afford::UnavailableError(e.what());
    }
  }

  vw::ServerHandlers handlers() {
    vw::ServerHandlers h;
    h.on_open = [this](vw::ClientId c) {
      AFFORD_LOG_INFO("client {} connected", c);
      bridge_->open(c);
    };
    h.on_text = [this](vw::ClientId c, std::string_view t) { bridge_->on_text(c, t); };
    h.on_close = [this](vw::ClientId c) {
      AFFORD_LOG_INFO("client {} left", c);
      bridge_->close(c);
    };
    h.index_html = [this] { return index_page(); };
    return h;
  }

  void wake() {
    {
      std::lock_guard lock(mutex_);
      woken_ = true;
    }
    cv_.notify_all();
  }

  // The topics of the project's types that some other participant writes, one channel each, and
  // the channels derived from them.
  std::vector<vw::Channel> channels_on(const afford::Node& node) {
    std::map<std::string, vw::Channel> by_topic;
    writers_.clear();
    derived_.clear();
    for (const auto& e : node.endpoints()) {
      if (!e.is_writer || by_topic.count(e.topic)) continue;
      if (excluded(e.topic)) continue;
      const auto* type = registry_.find(e.type);
      if (!type) continue;
      by_topic[e.topic] =
          vw::Channel{0, e.topic, "cdr", std::string(type->name), std::string(type->idl), "omgidl"};
      writers_[e.topic] = e;
      for (const auto& d : derived_defs_) {
        if (type->name != d.source_type) continue;
        const std::string topic = e.topic + d.suffix;
        const auto& schema = d.schema();
        by_topic[topic] = vw::Channel{0,           topic,       schema.encoding,
                                      schema.name, schema.text, schema.schema_encoding};
        derived_[topic] = e.topic;
      }
    }
    std::vector<vw::Channel> out;
    for (auto& [t, c] : by_topic) out.push_back(std::move(c));
    return out;
  }

  bool excluded(const std::string& topic) const {
    return exclude_ && std::regex_search(topic, *exclude_);
  }

  // A DDS reader for each topic a client watches (itself, or a channel derived from it), and none
  // for the others.
  void follow_wanted(afford::Node& node) {
    std::set<std::string> sources;
    for (const auto& topic : bridge_->wanted_topics())
      sources.insert(derived_.count(topic) ? derived_.at(topic) : topic);
    std::erase_if(readers_, [&](const auto& r) { return !sources.count(r.first); });
    for (const auto& source : sources) {
      if (readers_.count(source) || !writers_.count(source)) continue;
      const auto& w = writers_.at(source);
      readers_[source] = node.subscribe_any(source, *registry_.find(w.type), callbacks(source, w),
                                            afford::reader_qos_matching(w, kReaderDepth));
      AFFORD_LOG_INFO("reading '{}' ({}) for the clients", source, w.type);
    }
  }

  // A source topic's samples to its own channel (CDR) and to the derived ones that are watched.
  afford::ReaderCallbacks callbacks(const std::string& source, const afford::EndpointInfo& w) {
    DerivedOf derived;
    for (const auto& d : derived_defs_)
      if (w.type == d.source_type) derived.emplace_back(source + d.suffix, &d);
    afford::ReaderCallbacks cb;
    cb.on_cdr = [this, source](const uint8_t* cdr, std::size_t n, const afford::SampleInfo& i) {
      bridge_->deliver(source, static_cast<uint64_t>(i.reception_timestamp_ns), cdr, n);
    };
    if (!derived.empty())
      cb.on_sample = [this, derived](const void* sample, const afford::SampleInfo& i) {
        for (const auto& [topic, d] : derived) {
          if (!bridge_->is_wanted(topic)) continue;
          const std::string json = d->convert(sample);
          bridge_->deliver(topic, static_cast<uint64_t>(i.reception_timestamp_ns),
                           reinterpret_cast<const uint8_t*>(json.data()), json.size());
        }
      };
    return cb;
  }
  static constexpr int32_t kReaderDepth = 2;  // the newest samples: a viewer shows the present

  std::string index_page() const {
    std::string rows;
    for (const auto& c : bridge_->channels())
      rows += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", c.topic, c.schema_name);
    return fmt::format(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>afford-viewer</title></head>"
        "<body><h1>afford-viewer</h1><p>Foxglove or Lichtblick: open a <b>Foxglove WebSocket</b> "
        "connection to <code>ws://HOST:{}</code> (docs/viewer.md).</p>"
        "<table><tr><th>topic</th><th>type</th></tr>\n{}</table></body></html>\n",
        server_->port(), rows);
  }

  std::vector<Derived> derived_defs_;  // fixed after configure()
  std::unique_ptr<vw::ReachabilityPages> reachability_;
  afford::Subscription maps_sub_;
  afford::TypeRegistry registry_;
  std::optional<std::regex> exclude_;
  std::unique_ptr<vw::Bridge> bridge_;
  std::unique_ptr<vw::WsServer> server_;
  std::map<std::string, afford::EndpointInfo> writers_;  // run() thread
  std::map<std::string, std::string> derived_;           // derived topic -> source; run() thread
  std::map<std::string, afford::Subscription> readers_;  // run() thread
  std::mutex mutex_;
  std::condition_variable cv_;
  bool woken_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-viewer",
      "The system in Foxglove or Lichtblick: every topic as a Foxglove WebSocket channel",
      [] { return std::make_unique<Viewer>(); });
}
