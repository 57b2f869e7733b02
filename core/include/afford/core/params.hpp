#pragma once
// Component parameters: a YAML file plus `--set key=value` overrides, with typed, declared access.
// Every parameter is declared by the component with a default, a description and optional checks;
// a key that no one declared, a value of the wrong type or out of range is a ParameterError that
// names the key and where it came from (file and line, or --set).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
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
  bool runtime = false;       ///< changeable while the component runs (set())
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

  /// A parameter that can also change while the component runs (`afford param set`): on_change gets
  /// each new value after the checks, on the thread of the change (the component's parameter
  /// service); it may refuse the value by throwing ParameterError, and then nothing changes.
  template <class T>
  T declare_runtime(const std::string& name, const T& default_value, const std::string& description,
                    const ParamCheck<T>& check, std::function<void(const T&)> on_change);

  /// Changes a runtime parameter to `yaml`, checked as at start, and returns its entry. Throws
  /// ParameterError naming the problem: no such parameter, one fixed at start, a refused value.
  ParamInfo set(const std::string& name, const std::string& yaml);

  /// Value of a declared parameter; throws ParameterError for an undeclared one.
  template <class T>
  T get(const std::string& name) const;

  /// Throws ParameterError naming every given key that was not declared.
  void check_unknown() const;

  /// Every declared parameter with its current value (a copy: runtime changes come from another
  /// thread).
  std::vector<ParamInfo> effective() const;
  /// A component's --help: declare() records every parameter without checking its value (a
  /// required one has a default that its check refuses), so that all of them can be listed.
  void set_unchecked(bool unchecked) { unchecked_ = unchecked; }
  const std::string& source_file() const { return file_; }

 private:
  struct Given {
    std::string yaml;    ///< the value as YAML text
    std::string origin;  ///< "file.yaml:12" or "--set"
  };
  /// Converts and checks YAML text, passes the value to on_change, returns it as YAML text.
  using Setter = std::function<std::string(const std::string& yaml, const std::string& origin)>;
  template <class T>
  T declare_impl(const std::string& name, const T& default_value, const std::string& description,
                 const ParamCheck<T>& check, bool runtime);
  std::string known_names(bool runtime_only) const;

  std::string file_;
  std::map<std::string, Given> given_;
  std::vector<ParamInfo> effective_;  // guarded by *mutex_ once the component runs
  std::map<std::string, Setter> setters_;
  std::shared_ptr<std::mutex> mutex_ = std::make_shared<std::mutex>();  // shared: movable
  bool unchecked_ = false;
};

}  // namespace afford
