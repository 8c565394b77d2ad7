// One small deterministic random generator for everything that must draw the same numbers
// on every platform (std distributions are not portable across standard libraries): the
// simulator's human model and run-time roadmap seeds, the soundness campaign's scene
// generator. splitmix64 (Steele, Lea, Flood 2014).
#pragma once

#include <cstdint>

namespace rsc {

struct SplitMix64 {
  std::uint64_t s = 0;  ///< the state; set it to seed the generator
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1), 53 bits.
  double u01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uni(double a, double b) { return a + (b - a) * u01(); }
  /// An integer in [0, n) (n > 0; the modulo bias is negligible for the small n used).
  int below(std::uint64_t n) { return static_cast<int>(next() % n); }
  /// True with probability p.
  bool chance(double p) { return u01() < p; }
};

}  // namespace rsc
