// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/random.hpp"

namespace fidpose {

/// The simulator's deterministic PRNG: the core's xoshiro256** (core/random.hpp), seeded through
/// SplitMix64, with the distributions the simulator draws. The same seed gives the same sequence on
/// every platform. Not for cryptography.
class Rng {
 public:
  /// Seeds the generator; any value (0 included) is a valid seed.
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed) { gen_.seed(seed); }

  /// The next 64 random bits.
  std::uint64_t next() { return gen_.next(); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return uniformUnit(next()); }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n > 0), without modulo bias.
  std::uint32_t below(std::uint32_t n);
  /// A standard normal sample N(0, 1) (ziggurat method, Marsaglia and Tsang 2000).
  double gaussian();
  /// N(mean, sigma^2).
  double gaussian(double mean, double sigma) { return mean + sigma * gaussian(); }

 private:
  Xoshiro256StarStar gen_;
};

}  // namespace fidpose
