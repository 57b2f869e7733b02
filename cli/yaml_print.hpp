#pragma once
// Renders a sample's JSON as YAML-style text for `afford topic echo`, like `ros2 topic echo`.
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace afford::cli {

/// YAML (or JSON, a subset of it) text as JSON: plain scalars become numbers, true/false or null
/// where they read as one, quoted ones stay strings ('"12"'). A std::invalid_argument names the
/// line and column of a syntax error.
nlohmann::ordered_json json_from_yaml(const std::string& text);

/// Sequences cut by JsonOptions ({"size": N, "head": [...]}) print as their head and a comment.
void print_yaml(std::ostream& out, const nlohmann::ordered_json& j, int indent = 0);

}  // namespace afford::cli
