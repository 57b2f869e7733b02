#pragma once
// Levelled logging for every afford process (no DDS here: algorithm libraries log through it too).
// Records go to the console (stderr) and to every added sink; a component adds a sink that
// publishes them on the "afford/system/log" topic.
#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace afford::log {

enum class Level { trace = 0, debug, info, warn, error, fatal, off };

struct Record {
  Level level;
  std::chrono::system_clock::time_point stamp;
  std::string_view component;  ///< component instance name ("" outside a component)
  std::string_view message;
  std::string_view file;
  int line;
};

class Sink {
 public:
  virtual ~Sink() = default;
  /// Called with the logger's lock held: must not log itself.
  virtual void write(const Record& record) = 0;
};

/// Parses "trace", "debug", "info", "warn", "error", "fatal", "off"; throws std::invalid_argument.
Level parse_level(std::string_view text);
std::string_view level_name(Level level);

void set_level(Level level);
Level level();
inline bool enabled(Level l) {
  return l >= level() && l != Level::off;
}
void set_component(std::string name);
void set_console(bool enabled);
void add_sink(std::shared_ptr<Sink> sink);
void remove_sink(const std::shared_ptr<Sink>& sink);

void write(Level level, std::string_view file, int line, std::string_view message);

}  // namespace afford::log

#define AFFORD_LOG_AT(lvl, ...)                                                  \
  do {                                                                           \
    if (::afford::log::enabled(lvl))                                             \
      ::afford::log::write(lvl, __FILE__, __LINE__, ::fmt::format(__VA_ARGS__)); \
  } while (false)
#define AFFORD_LOG_TRACE(...) AFFORD_LOG_AT(::afford::log::Level::trace, __VA_ARGS__)
#define AFFORD_LOG_DEBUG(...) AFFORD_LOG_AT(::afford::log::Level::debug, __VA_ARGS__)
#define AFFORD_LOG_INFO(...) AFFORD_LOG_AT(::afford::log::Level::info, __VA_ARGS__)
#define AFFORD_LOG_WARN(...) AFFORD_LOG_AT(::afford::log::Level::warn, __VA_ARGS__)
#define AFFORD_LOG_ERROR(...) AFFORD_LOG_AT(::afford::log::Level::error, __VA_ARGS__)
#define AFFORD_LOG_FATAL(...) AFFORD_LOG_AT(::afford::log::Level::fatal, __VA_ARGS__)
