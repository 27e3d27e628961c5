#pragma once
// Uniform random numbers that are the same on every platform for a given seed: std::mt19937's output
// sequence is fixed by the standard, std::uniform_real_distribution's mapping to doubles is not.

#include <cstdint>
#include <random>

namespace active_hpe::sim {

class SeededUniform {
 public:
  explicit SeededUniform(uint32_t seed) : engine_(seed) {}

  // In [0, 1) with 53 random bits (two 32-bit draws, the way numpy's random_sample builds a double).
  double uniform01() {
    const uint64_t high = engine_() >> 5;  // 27 bits
    const uint64_t low = engine_() >> 6;   // 26 bits
    return static_cast<double>((high << 26) | low) * (1.0 / 9007199254740992.0);  // 2^-53
  }

  // In [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform01(); }

 private:
  std::mt19937 engine_;
};

}  // namespace active_hpe::sim
