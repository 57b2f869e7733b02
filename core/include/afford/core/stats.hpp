#pragma once
// Order statistics of measured values (latencies), for components' status and summaries.
#include <algorithm>
#include <cmath>
#include <vector>

namespace afford {

/// The q-quantile (0..1, nearest rank below) of v; 0 for an empty v. Reorders v (nth_element).
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), std::floor(q * (v.size() - 1))));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace afford
