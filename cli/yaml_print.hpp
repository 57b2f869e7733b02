#pragma once
// Renders a sample's JSON as YAML-style text for `afford topic echo`, like `ros2 topic echo`.
#include <ostream>

#include <nlohmann/json.hpp>

namespace afford::cli {

/// Sequences cut by JsonOptions ({"size": N, "head": [...]}) print as their head and a comment.
void print_yaml(std::ostream& out, const nlohmann::ordered_json& j, int indent = 0);

}  // namespace afford::cli
