// SplitMix64 (Steele et al.): a counter-based stream, the same on every
// platform. Value i of stream (seed, index) is a function of those alone, so
// samples are the same whatever the order or thread they are drawn in.
// Internal to the builder.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace handpose {

class CounterRandom {
 public:
  CounterRandom(uint64_t seed, uint64_t index)
      : state_(seed * 0x9E3779B97F4A7C15ull ^ (index + 1) * 0xD1B54A32D192ED03ull) {}
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return (Next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  double Normal() {  // Box-Muller, one value per call
    const double u1 = std::max(Uniform(), 1e-300), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t state_;
};

}  // namespace handpose
