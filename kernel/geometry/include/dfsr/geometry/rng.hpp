// Deterministic random numbers, identical on every platform and standard library.
// The standard engines' distributions differ between libraries, so dfsr never uses them.
#pragma once

#include <cstdint>

namespace dfsr {

/// SplitMix64: used to expand one 64-bit seed into well-mixed state words.
constexpr std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

/// Mixes two words into one (for deriving per-object seeds from a base seed and an id).
constexpr std::uint64_t HashCombine(std::uint64_t a, std::uint64_t b) {
  std::uint64_t s = a ^ (b + 0x9E3779B97F4A7C15ULL + (a << 6U) + (a >> 2U));
  return SplitMix64(s);
}

/// xoshiro256** generator. Small, fast, and owned by its caller (no global state), so every
/// algorithm that needs randomness is thread safe and reproducible from its seed.
class Rng {
 public:
  explicit constexpr Rng(std::uint64_t seed = 0x5EEDULL) {
    std::uint64_t sm = seed;
    for (auto& w : s_) w = SplitMix64(sm);
  }

  constexpr std::uint64_t Next() {
    const std::uint64_t result = Rotl(s_[1] * 5U, 7) * 9U;
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1), 53 random bits.
  constexpr double Uniform01() { return static_cast<double>(Next() >> 11U) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  constexpr double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  /// Uniform integer in [0, n), n > 0, unbiased (rejection on the top range).
  constexpr std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t x = Next();
    while (x >= limit) x = Next();
    return x % n;
  }

 private:
  static constexpr std::uint64_t Rotl(std::uint64_t x, int k) {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  std::uint64_t s_[4]{};
};

}  // namespace dfsr
