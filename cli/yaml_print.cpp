#include "yaml_print.hpp"

#include <cerrno>
#include <cstdlib>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace afford::cli {

namespace {

// A plain scalar as YAML 1.2's core schema reads it.
nlohmann::ordered_json scalar_json(const YAML::Node& n) {
  const std::string& v = n.Scalar();
  if (n.Tag() == "!") return v;  // quoted
  if (v == "true" || v == "True" || v == "TRUE") return true;
  if (v == "false" || v == "False" || v == "FALSE") return false;
  if (v == "null" || v == "~" || v.empty()) return nullptr;
  static const std::regex integer("[-+]?[0-9]+"),
      real("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  if (std::regex_match(v, integer)) {
    errno = 0;
    if (v[0] == '-') {
      const long long x = std::strtoll(v.c_str(), nullptr, 10);
      if (errno == 0) return x;
    } else {
      const unsigned long long x = std::strtoull(v.c_str(), nullptr, 10);
      if (errno == 0) return x;
    }
  }
  if (std::regex_match(v, real)) return std::strtod(v.c_str(), nullptr);
  if (v == ".inf" || v == "+.inf") return std::numeric_limits<double>::infinity();
  if (v == "-.inf") return -std::numeric_limits<double>::infinity();
  if (v == ".nan") return std::numeric_limits<double>::quiet_NaN();
  return v;
}

nlohmann::ordered_json node_json(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: {
      auto a = nlohmann::ordered_json::array();
      for (const auto& x : n) a.push_back(node_json(x));
      return a;
    }
    case YAML::NodeType::Map: {
      auto o = nlohmann::ordered_json::object();
      for (const auto& kv : n) o[kv.first.as<std::string>()] = node_json(kv.second);
      return o;
    }
    case YAML::NodeType::Scalar:
      return scalar_json(n);
    default:
      return nullptr;
  }
}

}  // namespace

nlohmann::ordered_json json_from_yaml(const std::string& text) {
  try {
    return node_json(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(
        fmt::format("not YAML: line {}, column {}: {}", e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

namespace {

bool is_cut_sequence(const nlohmann::ordered_json& j) {
  return j.is_object() && j.size() == 2 && j.contains("size") && j.contains("head") &&
         j["head"].is_array();
}

bool is_flat_array(const nlohmann::ordered_json& j) {
  for (const auto& e : j) {
    if (e.is_structured()) return false;
  }
  return true;
}

std::string scalar(const nlohmann::ordered_json& j) {
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    // Quote what YAML would read as something else (empty, numbers, booleans, special characters).
    if (s.empty() || s.find_first_of(":#{}[],&*?|<>=!%@`'\"\n") != std::string::npos ||
        s == "true" || s == "false" || s == "null" ||
        s.find_first_not_of("0123456789.-+eE") == std::string::npos) {
      return nlohmann::ordered_json(s).dump();
    }
    return s;
  }
  return j.dump();
}

std::string flow(const nlohmann::ordered_json& arr) {
  std::string s = "[";
  bool first = true;
  for (const auto& e : arr) {
    if (!first) s += ", ";
    s += scalar(e);
    first = false;
  }
  return s + "]";
}

}  // namespace

void print_yaml(std::ostream& out, const nlohmann::ordered_json& j, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (!j.is_object()) {
    out << pad << scalar(j) << "\n";
    return;
  }
  for (const auto& [key, v] : j.items()) {
    if (is_cut_sequence(v)) {
      out << pad << key << ": " << flow(v["head"]) << "  # " << v["size"].get<std::size_t>()
          << " elements, first " << v["head"].size() << " shown (--full prints all)\n";
    } else if (v.is_object()) {
      out << pad << key << ":\n";
      print_yaml(out, v, indent + 2);
    } else if (v.is_array() && is_flat_array(v)) {
      out << pad << key << ": " << flow(v) << "\n";
    } else if (v.is_array()) {
      out << pad << key << ":" << (v.empty() ? " []" : "") << "\n";
      for (const auto& e : v) {
        out << pad << "- ";
        if (e.is_object()) {
          std::ostringstream inner;
          print_yaml(inner, e, indent + 2);
          // The first line goes after "- ", the rest keep their indentation.
          std::string text = inner.str();
          out << text.substr(static_cast<std::size_t>(indent) + 2);
        } else {
          out << scalar(e) << "\n";
        }
      }
    } else {
      out << pad << key << ": " << scalar(v) << "\n";
    }
  }
}

}  // namespace afford::cli
