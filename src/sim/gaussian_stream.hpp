// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/random.hpp"

namespace fidpose {

/// The standard normal sequence of `Rng(seed).gaussian()`, sample for sample and bit for bit, written in
/// blocks as floats: the same xoshiro256** state seeded through SplitMix64 and the same 128-layer
/// ziggurat (Marsaglia and Tsang 2000, tables built by the same formulas), with the common case (one
/// draw, accepted in its layer's box, ~99 % of samples) inlined in the block loop and the rest out of
/// line. It exists for the sensor's per-pixel noise, where the call per sample of Rng::gaussian costs
/// about as much as the whole sample; a test checks that both give identical sequences.
///
///     GaussianStream noise(seed);
///     noise.fill(row, width);   // row[i] = float(the next Rng(seed).gaussian())
class GaussianStream {
 public:
  /// Seeds the stream as Rng(seed) is seeded.
  explicit GaussianStream(std::uint64_t seed);

  /// Writes the next `n` samples (n >= 0), each converted to float, to `out`. No allocation.
  void fill(float* out, int n);

  /// The next sample (double), as Rng::gaussian.
  double next();

 private:
  double slowPath(std::uint64_t bits);
  std::uint64_t bits();
  double uniform();

  Xoshiro256StarStar gen_;
};

}  // namespace fidpose
