#pragma once
// Strict reading of hand-written YAML files (robot descriptions, scenes, rules): every error names
// the file and line, unknown keys are refused, numbers must be finite. `Error` is the exception
// type the caller's API throws (constructible from a std::string).
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include <afford/core/files.hpp>

namespace afford::yaml {

template <class Error>
[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& what) {
  // A key that is not there has no line: yaml-cpp's Mark() would throw "invalid node" instead.
  if (!n.IsDefined()) throw Error(fmt::format("{}: {} (the key is missing)", file, what));
  throw Error(fmt::format("{}:{}: {}", file, n.Mark().line + 1, what));
}

/// The text of a file (for parse_text, so that messages keep the file's own line numbers): a
/// regular file of at most files::kMaxTextBytes (a device or FIFO would be read without end).
template <class Error>
std::string read_text(const std::string& path, const std::string& what) {
  try {
    return files::read_input(path, files::kMaxTextBytes, what);
  } catch (const files::FileError& e) {
    throw Error(e.what());
  }
}

/// Loads a YAML file; an unreadable or malformed file is an Error naming it (and the line).
template <class Error>
YAML::Node load_file(const std::string& path, const std::string& what) {
  const std::string text = read_text<Error>(path, what);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: malformed YAML: {}", path, e.mark.line + 1, e.msg));
  }
}

/// Parses YAML text; malformed YAML is an Error naming `source` and the line.
template <class Error>
YAML::Node parse_text(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: malformed YAML: {}", source, e.mark.line + 1, e.msg));
  }
}

template <class Error>
void check_keys(const std::string& file, const YAML::Node& map,
                const std::set<std::string>& allowed, const std::string& where) {
  if (!map.IsMap()) fail<Error>(file, map, fmt::format("{} must be a map", where));
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const auto key = kv.first.as<std::string>();
    // YAML keeps both of a duplicate key, a lookup sees the first only: the second is a mistake.
    if (!seen.insert(key).second)
      fail<Error>(file, kv.first, fmt::format("duplicate key '{}' in {}", key, where));
    if (!allowed.count(key)) {
      fail<Error>(file, kv.first,
                  fmt::format("unknown key '{}' in {} (expected one of: {})", key, where,
                              fmt::join(allowed, ", ")));
    }
  }
}

template <class Error>
double number(const std::string& file, const YAML::Node& n, const std::string& what) {
  double x;
  if (!n || !n.IsScalar() || !YAML::convert<double>::decode(n, x) || !std::isfinite(x)) {
    fail<Error>(file, n, fmt::format("{} must be a finite number", what));
  }
  return x;
}

template <class Error>
Eigen::Vector3d vec3(const std::string& file, const YAML::Node& n, const std::string& what) {
  if (!n.IsSequence() || n.size() != 3)
    fail<Error>(file, n, fmt::format("{} must be a list of 3 numbers", what));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    double x;
    if (!YAML::convert<double>::decode(n[i], x) || !std::isfinite(x)) {
      fail<Error>(file, n, fmt::format("{} must be a list of 3 finite numbers", what));
    }
    v[i] = x;
  }
  return v;
}

template <class Error>
bool boolean(const std::string& file, const YAML::Node& n, const std::string& what) {
  bool b;
  if (!n || !n.IsScalar() || !YAML::convert<bool>::decode(n, b))
    fail<Error>(file, n, fmt::format("{} must be true or false", what));  // not "bad conversion"
  return b;
}

template <class Error>
std::string str(const std::string& file, const YAML::Node& n, const std::string& what) {
  if (!n || !n.IsScalar()) fail<Error>(file, n, fmt::format("{} must be a string", what));
  return n.as<std::string>();
}

}  // namespace afford::yaml
