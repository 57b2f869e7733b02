#include "suggest.hpp"

#include <algorithm>
#include <numeric>

namespace afford::cli {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::vector<std::string> nearest(const std::string& word, const std::vector<std::string>& names) {
  std::vector<std::pair<std::size_t, std::string>> close;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(word, n);
    // A short word is within 2 edits of every short name: it must keep more than it changes.
    if (d <= kMaxSuggestDistance && d < n.size()) close.emplace_back(d, n);
  }
  std::stable_sort(close.begin(), close.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& [d, n] : close) out.push_back(n);
  for (const auto& n : names)
    if (!word.empty() && n.rfind(word, 0) == 0 && std::find(out.begin(), out.end(), n) == out.end())
      out.push_back(n);
  return out;
}

}  // namespace afford::cli
