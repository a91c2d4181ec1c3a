// src/montecarlo/random_nd.h — counter-based random numbers and uniform samples in R^d (internal).
//
// CounterRandom(seed, stream) is a SplitMix64 sequence started from a hash of (seed, stream): the
// numbers drawn for Monte-Carlo step i (or for point i) depend on (seed, i) only, never on which
// thread runs it, so a given seed gives the same result for any thread count.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace vcm::detail {

/// SplitMix64's finaliser (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a bijection of 64-bit words with full avalanche.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class CounterRandom {
 public:
  CounterRandom(std::uint64_t seed, std::uint64_t stream)
      : state_(mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ (stream * 0xD1B54A32D192ED03ull + 1))) {}

  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return mix64(state_);
  }
  /// Uniform in (0, 1): never 0 or 1, so log() and the inverse CDFs below stay finite.
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
  /// Uniform integer in [0, count), 0 < count <= 2^53 (⌊U·count⌋ for U on the 2^-53 grid: the
  /// probabilities differ from 1/count by at most 2^-53 relative).
  std::uint64_t below(std::uint64_t count) {
    const auto index = static_cast<std::uint64_t>(static_cast<double>(next() >> 11) * 0x1.0p-53 * static_cast<double>(count));
    return std::min(index, count - 1);
  }
  /// Standard normal (Box–Muller; the second value is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    const double angle = 2.0 * std::numbers::pi * uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// A uniform unit vector of S^{d−1} (normalised Gaussian vector), written to direction[0..d).
inline void random_direction(CounterRandom& random, int dimension, double* direction) {
  double squared_norm = 0.0;
  do {
    squared_norm = 0.0;
    for (int k = 0; k < dimension; ++k) {
      direction[k] = random.normal();
      squared_norm += direction[k] * direction[k];
    }
  } while (squared_norm < 1e-300);
  const double scale = 1.0 / std::sqrt(squared_norm);
  for (int k = 0; k < dimension; ++k) direction[k] *= scale;
}

/// A uniform point of the ball B(0, radius) in R^d: a uniform direction times radius·U^{1/d}.
inline void random_in_ball(CounterRandom& random, int dimension, double radius, double* point) {
  random_direction(random, dimension, point);
  const double length = radius * std::pow(random.uniform(), 1.0 / dimension);
  for (int k = 0; k < dimension; ++k) point[k] *= length;
}

/// Volume of the unit ball of R^d, ω_d = π^{d/2} / Γ(d/2 + 1).
inline double unit_ball_volume(int dimension) {
  return std::pow(std::numbers::pi, 0.5 * dimension) / std::tgamma(0.5 * dimension + 1.0);
}

/// Area of the unit sphere S^{d−1}, d·ω_d.
inline double unit_sphere_area(int dimension) { return dimension * unit_ball_volume(dimension); }

}  // namespace vcm::detail
