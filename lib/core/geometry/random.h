#pragma once
// Portable, seeded randomness: SplitMix64 bits turned into doubles by our own
// arithmetic, so the same seed gives the same objects on every platform and
// standard library (std::uniform_real_distribution is not specified exactly).

#include <cstdint>

namespace pullbounds::geometry {

class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next_bits() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_bits() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  int index(int n) { return static_cast<int>(uniform() * n); }

 private:
  uint64_t state_;
};

// A well-mixed child seed, so that item k of a seeded family has its own stream.
inline uint64_t derive_seed(uint64_t seed, uint64_t k) {
  Random r(seed ^ (0xD1B54A32D192ED03ull * (k + 1)));
  return r.next_bits();
}

}  // namespace pullbounds::geometry
