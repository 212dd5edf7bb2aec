#pragma once
/// @file sim_random.hpp
/// @brief Deterministic random numbers for the scan simulator.
///
/// Every draw goes through std::mt19937_64 (whose output sequence the C++ standard fixes) and the
/// hand-written transforms below, never through std::*_distribution (whose algorithms differ
/// between standard libraries), so one seed gives the same scene everywhere.

#include <cmath>
#include <cstdint>
#include <random>

namespace pare::sim {

/// @brief splitmix64 finaliser of @p a combined with @p b: independent seeds for sub-streams
///        (scene i of a dataset, frame j of a scene) from one base seed.
[[nodiscard]] inline std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t z = a + 0x9E3779B97F4A7C15ull * (b + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// @brief A seeded std::mt19937_64 with portable uniform/normal helpers. Not thread-safe: give
///        each thread (or each frame) its own instance seeded with mixSeed().
class SimRng {
public:
  explicit SimRng(std::uint64_t seed) : engine_(seed) {}

  /// @brief Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// @brief Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// @brief Uniform integer in [0, n) for n >= 1 (0 for n <= 0).
  int index(int n) { return n <= 0 ? 0 : static_cast<int>(uniform() * n); }
  /// @brief True with probability @p p.
  bool chance(double p) { return uniform() < p; }
  /// @brief Standard normal (Marsaglia's polar method; the second value is kept for the next call).
  double normal() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    hasSpare_ = true;
    return u * m;
  }
  /// @brief A fresh 64-bit value, e.g. to seed a sub-generator.
  std::uint64_t next() { return engine_(); }

private:
  std::mt19937_64 engine_;
  bool hasSpare_ = false;
  double spare_ = 0.0;
};

}  // namespace pare::sim
