#include "yaml_print.hpp"

#include <sstream>
#include <string>

namespace afford::cli {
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
