// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace fidpose::sim {

/// SplitMix64 step: advances `state` and returns a well-mixed 64-bit value (Steele, Lea, Flood 2014).
/// Used to seed Rng and to hash lattice coordinates.
std::uint64_t splitMix64(std::uint64_t& state);

/// A stateless 64-bit mix of `x` (SplitMix64's finaliser), for deterministic hashing.
std::uint64_t mix64(std::uint64_t x);

/// A small deterministic PRNG: xoshiro256** (Blackman, Vigna 2018), seeded through SplitMix64.
/// The same seed gives the same sequence on every platform. Not for cryptography.
class Rng {
 public:
  /// Seeds the generator; any value (0 included) is a valid seed.
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed);

  /// The next 64 random bits.
  std::uint64_t next();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n > 0), without modulo bias.
  std::uint32_t below(std::uint32_t n);
  /// A standard normal sample N(0, 1) (ziggurat method, Marsaglia and Tsang 2000).
  double gaussian();
  /// N(mean, sigma^2).
  double gaussian(double mean, double sigma) { return mean + sigma * gaussian(); }

 private:
  std::uint64_t s_[4] = {0, 0, 0, 0};
};

}  // namespace fidpose::sim
