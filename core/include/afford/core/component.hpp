#pragma once
// Component lifecycle: configure -> active -> shutdown, as one process.
//
//   class Talker : public afford::Component {
//     void configure(afford::ComponentContext& ctx) override { ... declare parameters, topics ... }
//     void run(afford::ComponentContext& ctx) override { ctx.every(period, [&] { ... }); }
//   };
//   int main(int argc, char** argv) {
//     return afford::run_component(argc, argv, "afford-example-talker", "what it does",
//                                  [] { return std::make_unique<Talker>(); });
//   }
//
// run_component parses the command line (--name, --params FILE, --set key=value, --domain,
// --log-level), creates the Node, publishes the ComponentStatus heartbeat (with DDS liveliness),
// the effective parameters (and serves changes of the runtime ones) and the log, handles
// SIGINT/SIGTERM (the component's run() sees stop_requested()), deletes every DDS entity on the way
// out and returns an exit code of exit_codes.hpp.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <afford/core/exit_codes.hpp>
#include <afford/core/heartbeat.hpp>
#include <afford/core/node.hpp>
#include <afford/core/params.hpp>

namespace afford {

/// Topics every component uses (docs/topics.md; kComponentStatusTopic: heartbeat.hpp).
inline constexpr const char* kParametersTopic = "afford/system/parameters";
inline constexpr const char* kLogTopic = "afford/system/log";
/// The service that changes a component's runtime parameters (`afford param set`; IDL
/// ParameterSetRequest): one per component, named after its instance.
inline std::string parameter_service_name(const std::string& component_name) {
  return std::string(kParametersTopic) + "/" + component_name;
}
/// Log records a component keeps for late-joining readers of kLogTopic.
inline constexpr int32_t kLogHistory = 100;

/// Something a component needs is not on this host (a kernel feature, a device): thrown from
/// configure() it ends the process with exit 69 (EX_UNAVAILABLE), which the scenario launcher does
/// not restart.
class UnavailableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ComponentContext {
 public:
  virtual ~ComponentContext() = default;
  virtual Node& node() = 0;
  virtual Parameters& params() = 0;
  virtual const std::string& name() const = 0;
  virtual bool stop_requested() const = 0;
  /// Ends the component as if it had received SIGTERM.
  virtual void request_stop() = 0;
  /// Waits until stop is requested or the timeout passes; true when stop was requested.
  virtual bool wait_for_stop(std::chrono::nanoseconds timeout) = 0;
  /// Reports an error in the heartbeat (last_error) without stopping.
  virtual void report_error(const std::string& error) = 0;

  void wait_for_stop() {
    while (!wait_for_stop(std::chrono::hours(1))) {
    }
  }
  /// Calls fn every period (no drift; skips missed periods) until stop is requested.
  void every(std::chrono::nanoseconds period, const std::function<void()>& fn);
  /// The same with a period read before each wait (a rate that changes at run time).
  void every(const std::function<std::chrono::nanoseconds()>& period,
             const std::function<void()>& fn);
};

class Component {
 public:
  virtual ~Component() = default;
  /// Declare parameters (ctx.params().declare), create publishers, subscriptions and services.
  /// Throw ParameterError for bad parameters (exit 78), anything else for other failures.
  virtual void configure(ComponentContext& ctx) = 0;
  /// The component's work while active. The default waits for the stop request (components that
  /// only react to subscriptions). Returning ends the component (exit 0).
  virtual void run(ComponentContext& ctx) { ctx.wait_for_stop(); }
  /// Called once after run() returns, before DDS entities are deleted.
  virtual void shutdown(ComponentContext&) {}
};

using ComponentFactory = std::function<std::unique_ptr<Component>()>;

/// The whole life of a component process; returns its exit code.
int run_component(int argc, char** argv, std::string_view kind, std::string_view description,
                  const ComponentFactory& factory);

}  // namespace afford
