#include <afford/core/log.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace afford::log {
namespace {

struct State {
  // Recursive: a sink that publishes may itself log a failure; in_sink below keeps that from
  // looping.
  std::recursive_mutex mutex;
  std::string component;
  bool console = true;
  bool color = ::isatty(STDERR_FILENO) != 0;
  std::vector<std::shared_ptr<Sink>> sinks;
};

State& state() {
  static State s;
  return s;
}

Level initial_level() {
  if (const char* env = std::getenv("AFFORD_LOG_LEVEL")) {
    try {
      return parse_level(env);
    } catch (const std::invalid_argument&) {
      std::fprintf(stderr, "afford: ignoring AFFORD_LOG_LEVEL='%s' (not a log level)\n", env);
    }
  }
  return Level::info;
}

std::atomic<Level>& current_level() {
  static std::atomic<Level> l{initial_level()};
  return l;
}

}  // namespace

Level parse_level(std::string_view text) {
  static constexpr std::string_view names[] = {"trace", "debug", "info", "warn",
                                               "error", "fatal", "off"};
  for (int i = 0; i < 7; ++i) {
    if (text == names[i]) return static_cast<Level>(i);
  }
  if (text == "warning") return Level::warn;
  throw std::invalid_argument(fmt::format(
      "unknown log level '{}' (expected trace, debug, info, warn, error, fatal or off)", text));
}

std::string_view level_name(Level level) {
  static constexpr std::string_view names[] = {"TRACE", "DEBUG", "INFO", "WARN",
                                               "ERROR", "FATAL", "OFF"};
  return names[static_cast<int>(level)];
}

void set_level(Level l) {
  current_level().store(l);
}
Level level() {
  return current_level().load(std::memory_order_relaxed);
}

void set_component(std::string name) {
  std::lock_guard lock(state().mutex);
  state().component = std::move(name);
}

void set_console(bool enabled) {
  std::lock_guard lock(state().mutex);
  state().console = enabled;
}

void add_sink(std::shared_ptr<Sink> sink) {
  std::lock_guard lock(state().mutex);
  state().sinks.push_back(std::move(sink));
}

void remove_sink(const std::shared_ptr<Sink>& sink) {
  std::lock_guard lock(state().mutex);
  auto& v = state().sinks;
  v.erase(std::remove(v.begin(), v.end(), sink), v.end());
}

void write(Level level, std::string_view file, int line, std::string_view message) {
  const auto now = std::chrono::system_clock::now();
  auto& s = state();
  std::lock_guard lock(s.mutex);
  if (s.console) {
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    std::tm tm{};
    localtime_r(&t, &tm);
    const auto ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() %
        1000;
    const char* color = "";
    const char* reset = "";
    if (s.color && level >= Level::warn) {
      color = level >= Level::error ? "\033[31m" : "\033[33m";
      reset = "\033[0m";
    }
    std::fprintf(stderr, "%02d:%02d:%02d.%03d %s%-5s%s [%s] %.*s\n", tm.tm_hour, tm.tm_min,
                 tm.tm_sec, static_cast<int>(ms), color, level_name(level).data(), reset,
                 s.component.empty() ? "afford" : s.component.c_str(),
                 static_cast<int>(message.size()), message.data());
  }
  thread_local bool in_sink = false;
  if (!s.sinks.empty() && !in_sink) {
    in_sink = true;
    const Record r{level, now, s.component, message, file, line};
    for (const auto& sink : s.sinks) {
      try {
        sink->write(r);
      } catch (...) {
        // a failing sink must not take the caller down; the console already has the record
      }
    }
    in_sink = false;
  }
}

}  // namespace afford::log
