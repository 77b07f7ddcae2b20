#pragma once
// Portable random numbers: std::mt19937_64's raw output (fixed by the standard) turned into
// uniforms by our own arithmetic, so every platform draws the same values from a seed.
#include <cstdint>
#include <random>

namespace twinpick::twin {

// SplitMix64's output function (Steele, Lea, Flood 2014): a well-mixed 64-bit value from z.
inline std::uint64_t MixBits64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// One SplitMix64 draw from state x: MixBits64 of x plus the golden-ratio increment.
inline std::uint64_t SplitMix64(std::uint64_t x) { return MixBits64(x + 0x9e3779b97f4a7c15ULL); }

class PortableRng {
 public:
  explicit PortableRng(std::uint64_t seed) : engine_(seed) {}

  // Raw 64-bit output of mt19937_64.
  std::uint64_t Next() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Uniform integer in [0, n) by rejection (no modulo bias); n >= 1.
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return x % n;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace twinpick::twin
