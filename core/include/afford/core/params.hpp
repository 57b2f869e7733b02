#pragma once
// Component parameters: a YAML file plus `--set key=value` overrides, with typed, declared access.
// Every parameter is declared by the component with a default, a description and optional checks;
// a key that no one declared, a value of the wrong type or out of range is a ParameterError that
// names the key and where it came from (file and line, or --set).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace afford {

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Checks applied to a declared value. Numbers: inclusive bounds; strings: allowed values.
template <class T>
struct ParamCheck {
  std::optional<double> min{};
  std::optional<double> max{};
  std::vector<std::string> one_of{};
  /// Lists: the allowed numbers of elements (empty: any), e.g. {3} for a point, {0, 3} for "none or
  /// a point".
  std::vector<std::size_t> sizes{};
  /// Returns an empty string when the value is fine, else why it is not.
  std::function<std::string(const T&)> custom{};
};

struct ParamInfo {
  std::string name;
  std::string type;
  std::string value;  ///< YAML text
  std::string description;
  bool from_default = true;
  std::string default_value;  ///< YAML text
  std::string range;          ///< its checks in words: "[0.01, 30]", "one of: cpu, wall", or ""
};

class Parameters {
 public:
  Parameters() = default;
  /// Reads `file` (may be empty: none) and applies `overrides` ("a.b=value", value in YAML syntax).
  /// Throws ParameterError on unreadable or malformed input.
  static Parameters load(const std::string& file, const std::vector<std::string>& overrides);

  /// Declares a parameter and returns its effective value. Supported T: bool, int, int64_t, double,
  /// std::string, std::vector<double>, std::vector<int>, std::vector<std::string>.
  template <class T>
  T declare(const std::string& name, const T& default_value, const std::string& description,
            const ParamCheck<T>& check = {});

  /// Value of a declared parameter; throws ParameterError for an undeclared one.
  template <class T>
  T get(const std::string& name) const;

  /// Throws ParameterError naming every given key that was not declared.
  void check_unknown() const;

  const std::vector<ParamInfo>& effective() const { return effective_; }
  /// A component's --help: declare() records every parameter without checking its value (a
  /// required one has a default that its check refuses), so that all of them can be listed.
  void set_unchecked(bool unchecked) { unchecked_ = unchecked; }
  const std::string& source_file() const { return file_; }

 private:
  struct Given {
    std::string yaml;    ///< the value as YAML text
    std::string origin;  ///< "file.yaml:12" or "--set"
  };
  std::string file_;
  std::map<std::string, Given> given_;
  std::vector<ParamInfo> effective_;
  bool unchecked_ = false;
};

}  // namespace afford
