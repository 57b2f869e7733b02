#include <afford/core/component.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/core/signals.hpp>
#include <afford/msg/system_traits.hpp>
#include <afford/msg/time.hpp>

#ifndef AFFORD_VERSION
#define AFFORD_VERSION "unknown"
#endif

namespace afford {
namespace {

class Context final : public ComponentContext {
 public:
  Context(std::string name, Parameters params)
      : name_(std::move(name)), params_(std::move(params)) {}
  Node& node() override { return *node_; }
  Parameters& params() override { return params_; }
  const std::string& name() const override { return name_; }
  bool stop_requested() const override { return stop_.load(); }
  void request_stop() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
  }
  bool wait_for_stop(std::chrono::nanoseconds timeout) override {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return stop_.load(); });
  }
  void report_error(const std::string& error) override {
    std::lock_guard lock(mutex_);
    last_error_ = error;
  }
  std::string last_error() {
    std::lock_guard lock(mutex_);
    return last_error_;
  }

  std::unique_ptr<Node> node_;
  /// configure() runs (loading files: a URDF, maps, a chart): a stop signal then ends the process
  /// at once, as loading cannot be interrupted; what its participant leaves in /dev/shm is removed
  /// by the next participant made on this PC.
  std::atomic<bool> configuring{false};

 private:
  std::string name_;
  Parameters params_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<bool> stop_{false};
  std::string last_error_;
};

msg::LogLevel to_msg(log::Level l) {
  switch (l) {
    case log::Level::trace:
      return msg::LOG_TRACE;
    case log::Level::debug:
      return msg::LOG_DEBUG;
    case log::Level::info:
      return msg::LOG_INFO;
    case log::Level::warn:
      return msg::LOG_WARN;
    case log::Level::error:
      return msg::LOG_ERROR;
    default:
      return msg::LOG_FATAL;
  }
}

// Log records on the log topic, with ROS 2's /rosout QoS: reliable keep-last (a full history drops
// its oldest record rather than blocking the component), transient local so that a tool started
// later still sees the recent records.
class DdsLogSink final : public log::Sink {
 public:
  DdsLogSink(Node& node) : pub_(node.publish<msg::LogRecord>(kLogTopic, Qos::state(kLogHistory))) {
    rec_.host(host_name());
    rec_.pid(static_cast<int32_t>(::getpid()));
  }
  void write(const log::Record& r) override {
    const auto ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(r.stamp.time_since_epoch()).count();
    msg::set_time(rec_.stamp(), ns);
    rec_.level(to_msg(r.level));
    rec_.component_name(std::string(r.component));
    rec_.message(std::string(r.message));
    rec_.file(std::string(r.file));
    rec_.line(static_cast<uint32_t>(r.line));
    pub_.publish(rec_);
  }
  void flush() { pub_.flush(std::chrono::milliseconds(500)); }

 private:
  Publisher<msg::LogRecord> pub_;
  msg::LogRecord rec_;  // guarded by the logger's lock
};

msg::Parameter to_msg(const ParamInfo& e) {
  msg::Parameter m;
  m.name(e.name);
  m.type(e.type);
  m.value(e.value);
  m.description(e.description);
  m.from_default(e.from_default);
  m.default_value(e.default_value);
  m.range(e.range);
  m.runtime(e.runtime);
  return m;
}

void publish_parameters(Publisher<msg::ParameterSet>& pub, const std::string& name,
                        const Parameters& p) {
  msg::ParameterSet set;
  set.component_name(name);
  set.source_file(p.source_file());
  for (const auto& e : p.effective()) set.parameters().push_back(to_msg(e));
  pub.publish(set);
}

// A log level as --log-level and the log_level parameter spell it ("info"; the log writes "INFO").
std::string level_word(log::Level level) {
  std::string w(log::level_name(level));
  std::transform(w.begin(), w.end(), w.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return w;
}

// Every component's own runtime parameter: its log level (as --log-level, which gives its default).
void declare_log_level(Parameters& p, log::Level start_level) {
  std::vector<std::string> levels;
  for (int l = static_cast<int>(log::Level::trace); l <= static_cast<int>(log::Level::off); ++l)
    levels.push_back(level_word(static_cast<log::Level>(l)));
  const auto level = p.declare_runtime<std::string>(
      "log_level", level_word(start_level),
      "the least severe log record written (default: --log-level, AFFORD_LOG_LEVEL, else info)",
      {.one_of = levels}, [](const std::string& v) { log::set_level(log::parse_level(v)); });
  log::set_level(log::parse_level(level));
}

// The component's parameter service (parameter_service_name): changes a runtime parameter and
// republishes the ParameterSet.
using ParameterServer = ServiceServer<msg::ParameterSetRequest, msg::ParameterSetReply>;
std::unique_ptr<ParameterServer> serve_parameters(Context& ctx,
                                                  Publisher<msg::ParameterSet>& params_pub) {
  return std::make_unique<ParameterServer>(
      ctx.node(), parameter_service_name(ctx.name()),
      [&ctx, &params_pub](const msg::ParameterSetRequest& req) {
        const auto before = ctx.params().effective();
        const auto old = std::find_if(before.begin(), before.end(),
                                      [&](const ParamInfo& e) { return e.name == req.name(); });
        ParamInfo now;
        try {
          now = ctx.params().set(req.name(), req.value());
        } catch (const ParameterError& e) {
          AFFORD_LOG_WARN("refused a parameter change: {}", e.what());
          throw BadRequest(e.what());
        }
        AFFORD_LOG_INFO("parameter {} set at run time: {} (was {})", now.name, now.value,
                        old->value);
        publish_parameters(params_pub, ctx.name(), ctx.params());
        msg::ParameterSetReply reply;
        reply.parameter(to_msg(now));
        reply.previous_value(old->value);
        return reply;
      });
}

}  // namespace

void ComponentContext::every(std::chrono::nanoseconds period, const std::function<void()>& fn) {
  every([period] { return period; }, fn);
}

void ComponentContext::every(const std::function<std::chrono::nanoseconds()>& period_now,
                             const std::function<void()>& fn) {
  auto next = std::chrono::steady_clock::now();
  while (!stop_requested()) {
    fn();
    const auto period = period_now();
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now + period - (now - next) % period;  // skip missed periods
    if (wait_for_stop(next - now)) return;
  }
}

namespace {

struct CommandLine {
  std::string name, params_file, level;
  std::vector<std::string> sets;
  int domain = -1;
  bool help = false;  ///< --help: the options were printed, the parameters follow
};

// The common options of every component; nullopt to go on, else the exit code (--help, errors).
std::optional<int> parse_command_line(int argc, char** argv, std::string_view kind,
                                      std::string_view description, CommandLine& cl) {
  cl.name = std::string(kind);
  CLI::App app{std::string(description), std::string(kind)};
  app.add_option("--name", cl.name, "component instance name (unique in a scenario)")
      ->capture_default_str();
  app.add_option("-p,--params", cl.params_file, "YAML parameter file")->check(CLI::ExistingFile);
  app.add_option("-s,--set", cl.sets,
                 "override a parameter: key=value (value in YAML), repeatable");
  app.add_option("--domain", cl.domain, "DDS domain id (default: AFFORD_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", cl.level,
                 "trace, debug, info, warn, error (default: AFFORD_LOG_LEVEL, else info)");
  app.set_version_flag("--version", AFFORD_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);
    cl.help = true;
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  log::set_component(cl.name);
  if (!cl.level.empty()) {
    try {
      log::set_level(log::parse_level(cl.level));
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "%s: --log-level: %s\n", cl.name.c_str(), e.what());
      return kExitUsage;
    }
  }
  return std::nullopt;
}

// The context (parameters, DDS node) of a component; the exit code when it cannot be made.
int make_context(const CommandLine& cl, std::unique_ptr<Context>& ctx) {
  try {
    ctx = std::make_unique<Context>(cl.name, Parameters::load(cl.params_file, cl.sets));
    Node::Options no;
    no.name = cl.name;
    if (cl.domain >= 0) no.domain_id = cl.domain;
    ctx->node_ = std::make_unique<Node>(no);
  } catch (const ParameterError& e) {
    AFFORD_LOG_ERROR("{}", e.what());
    return kExitConfig;
  } catch (const std::invalid_argument& e) {
    AFFORD_LOG_ERROR("configuration: {}", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    AFFORD_LOG_ERROR("DDS: {}", e.what());
    return kExitUnavailable;
  }
  return kExitOk;
}

// A stop signal before configure(): nothing is loaded, the component ends as stopped.
struct StoppedEarly {};

// Context::configuring while configure() runs (also when it throws).
class Configuring {
 public:
  explicit Configuring(Context& ctx) : ctx_(ctx) { ctx_.configuring = true; }
  ~Configuring() { ctx_.configuring = false; }
  Configuring(const Configuring&) = delete;
  Configuring& operator=(const Configuring&) = delete;

 private:
  Context& ctx_;
};

// configure, run and shut down a component on its context, with its heartbeat and DDS log sink.
int run_on(Context& ctx, std::string_view kind, const ComponentFactory& factory) {
  std::shared_ptr<DdsLogSink> log_sink;
  std::unique_ptr<Heartbeat> heartbeat_ptr;
  try {
    log_sink = std::make_shared<DdsLogSink>(ctx.node());
    heartbeat_ptr = std::make_unique<Heartbeat>(ctx.node(), ctx.name(), std::string(kind),
                                                [&ctx] { return ctx.last_error(); });
  } catch (const std::exception& e) {
    AFFORD_LOG_ERROR("DDS: cannot create the system topics: {}", e.what());
    return kExitUnavailable;
  }
  log::add_sink(log_sink);
  Heartbeat& heartbeat = *heartbeat_ptr;
  heartbeat.set_state(msg::COMPONENT_CONFIGURING);
  int rc = kExitOk;
  msg::ComponentState final_state = msg::COMPONENT_FINISHED;
  std::unique_ptr<Component> component;
  const auto fail = [&](int code, const std::string& what) {
    AFFORD_LOG_ERROR("{}", what);
    ctx.report_error(what);
    final_state = msg::COMPONENT_FAILED;
    rc = code;
  };
  try {
    component = factory();
    if (ctx.stop_requested()) throw StoppedEarly();  // a stop signal came while DDS started
    declare_log_level(ctx.params(), log::level());
    {
      const Configuring loading(ctx);
      component->configure(ctx);
    }
    ctx.params().check_unknown();
    auto params_pub = ctx.node().publish<msg::ParameterSet>(kParametersTopic, Qos::state());
    publish_parameters(params_pub, ctx.name(), ctx.params());
    auto params_server = serve_parameters(ctx, params_pub);
    heartbeat.set_state(msg::COMPONENT_ACTIVE);
    heartbeat.start_thread();
    AFFORD_LOG_INFO("active on DDS domain {}", ctx.node().domain_id());
    component->run(ctx);
    heartbeat.set_state(msg::COMPONENT_SHUTTING_DOWN);
    params_server.reset();  // no change reaches the component while it shuts down
    component->shutdown(ctx);
    params_pub.reset();
  } catch (const StoppedEarly&) {
    AFFORD_LOG_INFO("stopped before configuring");
  } catch (const ParameterError& e) {
    fail(kExitConfig, e.what());
  } catch (const DdsError& e) {
    fail(kExitUnavailable, fmt::format("DDS: {}", e.what()));
  } catch (const UnavailableError& e) {
    fail(kExitUnavailable, e.what());
  } catch (const std::exception& e) {
    fail(kExitFailure, e.what());
  } catch (...) {
    fail(kExitSoftware, "unknown exception");
  }
  component.reset();  // its DDS entities go before the node
  heartbeat.finish(final_state);
  log::remove_sink(log_sink);
  log_sink->flush();  // the last records (the reason of a stop) reach the readers
  return rc;
}

// --help, after the options: the parameters the component declares, with their defaults and
// checks. They are declared in configure(), so it runs here without a file or --set (nothing is
// started; its log quiet); what it declared before an input it needs was missing is printed.
int print_parameters(const CommandLine& cl, const ComponentFactory& factory) {
  const log::Level start_level = log::level();
  log::set_level(log::Level::off);
  std::unique_ptr<Context> ctx;
  if (make_context(cl, ctx) != kExitOk) return kExitOk;
  ctx->params().set_unchecked(true);
  std::string stopped;
  try {
    declare_log_level(ctx->params(), start_level);
    log::set_level(log::Level::off);
    const auto component = factory();
    const Configuring loading(*ctx);
    component->configure(*ctx);
  } catch (const std::exception& e) {
    stopped = e.what();
  }
  fmt::print("\nParameters (-p FILE, --set NAME=VALUE):\n");
  for (const auto& p : ctx->params().effective())
    fmt::print("  {}: {} = {}{}{}\n      {}\n", p.name, p.type, p.default_value,
               p.range.empty() ? "" : ", " + p.range, p.runtime ? " (changeable at run time)" : "",
               p.description);
  if (!stopped.empty())
    fmt::print("  (the component's setup stopped early without its inputs: {})\n", stopped);
  return kExitOk;
}

}  // namespace

int run_component(int argc, char** argv, std::string_view kind, std::string_view description,
                  const ComponentFactory& factory) {
  CommandLine cl;
  if (const auto rc = parse_command_line(argc, argv, kind, description, cl)) return *rc;
  if (cl.help) return print_parameters(cl, factory);
  std::atomic<Context*> ctx_ptr{nullptr};
  std::atomic<int> signals{0};
  // Before any thread exists (see StopSignals).
  StopSignals watcher([&](int sig) {
    if (signals.fetch_add(1) == 0) {
      AFFORD_LOG_INFO("received {}, shutting down", sig == SIGINT ? "SIGINT" : "SIGTERM");
    }
    Context* c = ctx_ptr.load();
    if (c && c->configuring) {
      AFFORD_LOG_INFO("stopped while loading");
      std::fflush(stdout);
      std::fflush(stderr);
      std::_Exit(kExitOk);
    }
    if (c) c->request_stop();
  });
  std::unique_ptr<Context> ctx;
  if (const int rc = make_context(cl, ctx); rc != kExitOk) return rc;
  ctx_ptr = ctx.get();
  if (signals.load() > 0) ctx->request_stop();
  const int rc = run_on(*ctx, kind, factory);
  ctx_ptr = nullptr;
  ctx.reset();  // deletes the participant: no shared-memory segment is left behind
  return rc;
}

}  // namespace afford
