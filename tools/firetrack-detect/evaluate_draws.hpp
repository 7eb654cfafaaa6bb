#pragma once
// The evaluation's seeded draws: the same with every standard library
// (std:: distributions are not): splitmix64 for the seed, mt19937_64's
// fixed sequence, and uniform doubles from its top 53 bits.

#include <cstdint>
#include <random>

namespace firetrack::tools {

class Draws {
 public:
  Draws(std::uint64_t seed, std::uint64_t index)
      : engine_(mix(seed * 0x9E3779B97F4A7C15ULL + index)) {}
  double uniform(double low, double high) {
    return low + (high - low) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  bool chance(double share) { return uniform(0.0, 1.0) < share; }
  std::uint64_t bits() { return engine_(); }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::mt19937_64 engine_;
};

}  // namespace firetrack::tools
