#pragma once
// Validators of the CLI's numbers (issue 25). Counts (samples, seeds, window sizes): CLI11 reads
// "-1" into an unsigned option as 2^64 - 1 (`reachability generate --samples -1` ran forever).
// Durations (--wait, --timeout): NaN, infinities and negatives waited forever or not at all.
#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

#include <afford/core/files.hpp>

namespace afford::cli {

inline const CLI::Validator kCount(
    [](std::string& text) -> std::string {
      return files::parse_count(text) ? std::string()
                                      : "'" + text + "' is not a count (digits only, no sign)";
    },
    "COUNT");

/// A finite number in [lo, hi]: CLI::Range lets NaN through (every comparison with it is false).
inline CLI::Validator finite_range(double lo, double hi, const std::string& what = "a number") {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        try {
          size_t used = 0;
          const double x = std::stod(text, &used);
          if (used == text.size() && std::isfinite(x) && x >= lo && x <= hi) return {};
        } catch (const std::exception&) {
        }
        return "'" + text + "' is not " + what + " from " + CLI::detail::to_string(lo) + " to " +
               CLI::detail::to_string(hi);
      },
      "[" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

/// Seconds: finite, from 0 to a day (a wait longer than that is a mistake, not a wish).
inline const CLI::Validator kSeconds = finite_range(0, 86400, "a duration in seconds");

}  // namespace afford::cli
