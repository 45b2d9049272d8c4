#pragma once
// Deterministic random numbers: std::mt19937_64 is fully specified by the standard, but the
// std:: distributions are not, so the distributions are implemented here. Each consumer
// derives its own stream from (seed, purpose, index), so results do not depend on the order
// in which threads run.

#include <cmath>
#include <cstdint>
#include <random>

namespace s4d::synth {

// SplitMix64 finalizer: spreads nearby integers over the whole 64-bit range.
inline std::uint64_t mixBits(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(mixBits(seed)) {}
  // A stream for one purpose (a small constant) and one index (a frame number).
  Rng(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index)
      : engine_(mixBits(mixBits(seed) ^ mixBits(purpose * 0x100000001B3ull + 1) ^
                        mixBits(index + 0x51ED27ull))) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : engine_() % n; }
  bool chance(double p) { return uniform() < p; }
  // Standard normal by Box-Muller (both values used).
  double normal() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 1e-300) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    constexpr double kTwoPi = 6.283185307179586;
    spare_ = r * std::sin(kTwoPi * u2);
    hasSpare_ = true;
    return r * std::cos(kTwoPi * u2);
  }
  double normal(double sigma) { return sigma * normal(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool hasSpare_ = false;
};

// Purposes of the random streams (keep values stable: they define the output).
enum RngPurpose : std::uint64_t {
  kRngLidar = 1,
  kRngImu = 2,
  kRngDetections = 3,
  kRngScanner = 4,
  kRngSceneMap = 5,
  kRngPassersBy = 6,
  kRngMotion = 7,
};

}  // namespace s4d::synth
