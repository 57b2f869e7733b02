#pragma once
// "Did you mean ...?" for a mistyped subcommand, as git and cargo do.
#include <string>
#include <vector>

namespace afford::cli {

/// Levenshtein distance: insertions, deletions and substitutions of one character each.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The names nearest to the mistyped `word`, best first: those within kMaxSuggestDistance edits
/// (ties in the order given), then those that start with it.
std::vector<std::string> nearest(const std::string& word, const std::vector<std::string>& names);

/// Edits at most for a suggestion: "lst" -> "list", "topc" -> "topic", not "hz" -> "ik".
inline constexpr std::size_t kMaxSuggestDistance = 2;

}  // namespace afford::cli
