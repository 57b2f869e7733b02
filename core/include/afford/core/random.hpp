#pragma once
// SplitMix64 (Steele, Lea, Flood 2014): a tiny counter-based generator. Seeding one stream per work
// item (sample i, pixel i, frame i) makes results independent of thread count and scheduling.
#include <cmath>
#include <cstdint>

namespace afford {

struct SplitMix64 {
  uint64_t state;

  /// A stream for item `i` of a run seeded with `seed` (distinct, well-mixed states for nearby i).
  static SplitMix64 for_item(uint64_t seed, uint64_t i) {
    return SplitMix64{seed * 0xD1B54A32D192ED03ull ^ (i + 1) * 0x9E3779B97F4A7C15ull};
  }
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  /// Standard normal variate (Box-Muller; one of the pair is dropped for simplicity).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log() stays finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  /// Uniform integer in [0, n), n > 0.
  uint64_t below(uint64_t n) { return next() % n; }
};

}  // namespace afford
