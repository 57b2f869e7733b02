#include <afford/core/params.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <afford/core/files.hpp>

namespace afford {
namespace {

std::string dump_flow(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  out.SetMapFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

template <class T>
struct TypeName;
template <>
struct TypeName<bool> {
  static constexpr const char* v = "bool";
};
template <>
struct TypeName<int> {
  static constexpr const char* v = "int";
};
template <>
struct TypeName<int64_t> {
  static constexpr const char* v = "int";
};
template <>
struct TypeName<double> {
  static constexpr const char* v = "double";
};
template <>
struct TypeName<std::string> {
  static constexpr const char* v = "string";
};
template <>
struct TypeName<std::vector<double>> {
  static constexpr const char* v = "double_list";
};
template <>
struct TypeName<std::vector<int>> {
  static constexpr const char* v = "int_list";
};
template <>
struct TypeName<std::vector<std::string>> {
  static constexpr const char* v = "string_list";
};

// yaml-cpp converts leniently (a string "1" is fine as int, which we want, but so is "1" as a
// string, which we also want); these checks add what it does not: no lists where scalars are
// expected, no maps, finite numbers.
template <class T>
T convert(const YAML::Node& node, const std::string& name, const std::string& origin) {
  const auto fail = [&](const std::string& why) {
    return ParameterError(
        fmt::format("parameter '{}' ({}): {}, got '{}'", name, origin, why, dump_flow(node)));
  };
  if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<int>> ||
                std::is_same_v<T, std::vector<std::string>>) {
    if (!node.IsSequence()) throw fail(fmt::format("expected a list ({})", TypeName<T>::v));
    T out;
    for (const auto& e : node) out.push_back(convert<typename T::value_type>(e, name, origin));
    return out;
  } else {
    if (!node.IsScalar()) throw fail(fmt::format("expected a single value ({})", TypeName<T>::v));
    T v{};
    if (!YAML::convert<T>::decode(node, v)) {
      throw fail(fmt::format("expected {}", TypeName<T>::v));
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) throw fail("expected a finite number");
    }
    return v;
  }
}

template <class T>
std::string to_yaml(const T& v) {
  YAML::Node n;
  n = v;
  return dump_flow(n);
}

void flatten(const YAML::Node& node, const std::string& prefix, const std::string& file,
             std::map<std::string, std::string>& yaml, std::map<std::string, std::string>& origin) {
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    if (kv.second.IsMap()) {
      flatten(kv.second, full, file, yaml, origin);
    } else {
      if (yaml.count(full)) {
        throw ParameterError(fmt::format("{}:{}: parameter '{}' is given twice", file,
                                         kv.first.Mark().line + 1, full));
      }
      yaml[full] = dump_flow(kv.second);
      origin[full] = fmt::format("{}:{}", file, kv.first.Mark().line + 1);
    }
  }
}

}  // namespace

Parameters Parameters::load(const std::string& file, const std::vector<std::string>& overrides) {
  Parameters p;
  p.file_ = file;
  std::map<std::string, std::string> yaml, origin;
  if (!file.empty()) {
    std::string text;
    try {
      text = files::read_input(file, files::kMaxTextBytes, "parameter file");
    } catch (const files::FileError& e) {
      throw ParameterError(e.what());
    }
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ParameterError(fmt::format("{}:{}:{}: malformed YAML: {}", file, e.mark.line + 1,
                                       e.mark.column + 1, e.msg));
    }
    if (root.IsDefined() && !root.IsNull()) {
      if (!root.IsMap()) {
        throw ParameterError(
            fmt::format("{}: expected a map of parameters at the top level", file));
      }
      flatten(root, "", file, yaml, origin);
    }
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ParameterError(fmt::format("--set '{}': expected key=value", o));
    }
    const std::string key = o.substr(0, eq);
    const std::string value = o.substr(eq + 1);
    try {
      (void)YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw ParameterError(
          fmt::format("--set {}: value '{}' is not valid YAML: {}", key, value, e.msg));
    }
    yaml[key] = value;
    origin[key] = "--set";
  }
  for (auto& [k, v] : yaml) p.given_[k] = Given{v, origin[k]};
  return p;
}

// Throws fail(why) when value breaks one of the checks.
template <class T, class Fail>
void check_value(const T& value, const ParamCheck<T>& check, const Fail& fail) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    if (check.min && static_cast<double>(value) < *check.min) {
      throw fail(fmt::format("is below the minimum {}", *check.min));
    }
    if (check.max && static_cast<double>(value) > *check.max) {
      throw fail(fmt::format("is above the maximum {}", *check.max));
    }
  }
  if constexpr (std::is_same_v<T, std::string>) {
    if (!check.one_of.empty() &&
        std::find(check.one_of.begin(), check.one_of.end(), value) == check.one_of.end()) {
      throw fail(fmt::format("is not one of [{}]", fmt::join(check.one_of, ", ")));
    }
  }
  if constexpr (requires { value.size(); } && !std::is_same_v<T, std::string>) {
    if (!check.sizes.empty() &&
        std::find(check.sizes.begin(), check.sizes.end(), value.size()) == check.sizes.end()) {
      throw fail(fmt::format("has {} elements, expected {}", value.size(),
                             fmt::join(check.sizes, " or ")));
    }
  }
  if (check.custom) {
    if (auto why = check.custom(value); !why.empty()) throw fail(why);
  }
}

// A parameter's checks in words, for --help and the docs ("" when it has none but its type).
template <class T>
std::string range_of(const ParamCheck<T>& c) {
  std::vector<std::string> parts;
  if (c.min && c.max)
    parts.push_back(fmt::format("[{}, {}]", *c.min, *c.max));
  else if (c.min)
    parts.push_back(fmt::format(">= {}", *c.min));
  else if (c.max)
    parts.push_back(fmt::format("<= {}", *c.max));
  if (!c.one_of.empty()) parts.push_back(fmt::format("one of: {}", fmt::join(c.one_of, ", ")));
  if (!c.sizes.empty()) parts.push_back(fmt::format("{} elements", fmt::join(c.sizes, " or ")));
  if (c.custom) parts.push_back("checked");
  return fmt::format("{}", fmt::join(parts, "; "));
}

template <class T>
T Parameters::declare_impl(const std::string& name, const T& default_value,
                           const std::string& description, const ParamCheck<T>& check,
                           bool runtime) {
  std::lock_guard lock(*mutex_);
  for (const auto& e : effective_) {
    if (e.name == name) throw ParameterError(fmt::format("parameter '{}' is declared twice", name));
  }
  T value = default_value;
  bool from_default = true;
  std::string origin = "default";
  if (auto it = given_.find(name); it != given_.end()) {
    YAML::Node node;
    try {
      node = YAML::Load(it->second.yaml);
    } catch (const YAML::Exception& e) {
      throw ParameterError(fmt::format("parameter '{}' ({}): {}", name, it->second.origin, e.msg));
    }
    value = convert<T>(node, name, it->second.origin);
    from_default = false;
    origin = it->second.origin;
  }
  effective_.push_back(ParamInfo{name, TypeName<T>::v, to_yaml(value), description, from_default,
                                 to_yaml(default_value), range_of(check), runtime});
  if (unchecked_) return value;
  check_value(value, check, [&](const std::string& why) {
    effective_.pop_back();
    return ParameterError(
        fmt::format("parameter '{}' ({}): value {} {}", name, origin, to_yaml(value), why));
  });
  return value;
}

template <class T>
T Parameters::declare(const std::string& name, const T& default_value,
                      const std::string& description, const ParamCheck<T>& check) {
  return declare_impl(name, default_value, description, check, false);
}

template <class T>
T Parameters::declare_runtime(const std::string& name, const T& default_value,
                              const std::string& description, const ParamCheck<T>& check,
                              std::function<void(const T&)> on_change) {
  const T value = declare_impl(name, default_value, description, check, true);
  setters_[name] = [name, check, on_change = std::move(on_change)](const std::string& yaml,
                                                                   const std::string& origin) {
    YAML::Node node;
    try {
      node = YAML::Load(yaml);
    } catch (const YAML::Exception& e) {
      throw ParameterError(fmt::format("parameter '{}' ({}): '{}' is not valid YAML: {}", name,
                                       origin, yaml, e.msg));
    }
    const T v = convert<T>(node, name, origin);
    check_value(v, check, [&](const std::string& why) {
      return ParameterError(
          fmt::format("parameter '{}' ({}): value {} {}", name, origin, to_yaml(v), why));
    });
    if (on_change) on_change(v);
    return to_yaml(v);
  };
  return value;
}

ParamInfo Parameters::set(const std::string& name, const std::string& yaml) {
  Setter setter;
  {
    std::lock_guard lock(*mutex_);
    const bool declared = std::any_of(effective_.begin(), effective_.end(),
                                      [&](const ParamInfo& e) { return e.name == name; });
    if (!declared)
      throw ParameterError(
          fmt::format("no parameter '{}'; this component has: {}", name, known_names(false)));
    const auto it = setters_.find(name);
    if (it == setters_.end())
      throw ParameterError(fmt::format(
          "parameter '{}' is fixed at start (give it in the parameter file or with --set "
          "{}=...); changeable at run time: {}",
          name, name, known_names(true)));
    setter = it->second;
  }
  // Unlocked: on_change may read the parameters.
  const std::string value = setter(yaml, "set at run time");
  std::lock_guard lock(*mutex_);
  for (auto& e : effective_) {
    if (e.name != name) continue;
    e.value = value;
    e.from_default = false;
    return e;
  }
  throw ParameterError(fmt::format("parameter '{}' vanished while it was set", name));
}

std::vector<ParamInfo> Parameters::effective() const {
  std::lock_guard lock(*mutex_);
  return effective_;
}

// The declared names, for an error message ("none" when there are none); mutex_ held.
std::string Parameters::known_names(bool runtime_only) const {
  std::vector<std::string> names;
  for (const auto& e : effective_)
    if (!runtime_only || e.runtime) names.push_back(e.name);
  return names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
}

template <class T>
T Parameters::get(const std::string& name) const {
  std::lock_guard lock(*mutex_);
  for (const auto& e : effective_) {
    if (e.name != name) continue;
    if (e.type != TypeName<T>::v) {
      throw ParameterError(
          fmt::format("parameter '{}' is a {}, not a {}", name, e.type, TypeName<T>::v));
    }
    return convert<T>(YAML::Load(e.value), name, "effective");
  }
  throw ParameterError(fmt::format("parameter '{}' was not declared", name));
}

void Parameters::check_unknown() const {
  std::lock_guard lock(*mutex_);
  std::vector<std::string> unknown;
  for (const auto& [k, g] : given_) {
    bool declared = false;
    for (const auto& e : effective_) declared = declared || e.name == k;
    if (!declared) unknown.push_back(fmt::format("'{}' ({})", k, g.origin));
  }
  if (unknown.empty()) return;
  throw ParameterError(fmt::format("unknown parameter{} {}; this component has: {}",
                                   unknown.size() > 1 ? "s" : "", fmt::join(unknown, ", "),
                                   known_names(false)));
}

#define AFFORD_PARAM_INSTANTIATE(T)                                                           \
  template T Parameters::declare<T>(const std::string&, const T&, const std::string&,         \
                                    const ParamCheck<T>&);                                    \
  template T Parameters::get<T>(const std::string&) const;                                    \
  template T Parameters::declare_runtime<T>(const std::string&, const T&, const std::string&, \
                                            const ParamCheck<T>&, std::function<void(const T&)>);
AFFORD_PARAM_INSTANTIATE(bool)
AFFORD_PARAM_INSTANTIATE(int)
AFFORD_PARAM_INSTANTIATE(int64_t)
AFFORD_PARAM_INSTANTIATE(double)
AFFORD_PARAM_INSTANTIATE(std::string)
AFFORD_PARAM_INSTANTIATE(std::vector<double>)
AFFORD_PARAM_INSTANTIATE(std::vector<int>)
AFFORD_PARAM_INSTANTIATE(std::vector<std::string>)
#undef AFFORD_PARAM_INSTANTIATE

}  // namespace afford
