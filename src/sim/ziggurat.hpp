// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to the sim module (rng.cpp, gaussian_stream.cpp): the ziggurat tables and sampling loop of
// Rng::gaussian, defined once so that GaussianStream draws exactly what Rng draws.

#include <cmath>
#include <cstdint>

namespace fidpose::detail {

/// Tables of a 128-layer ziggurat for the half-normal density f(x) = exp(-x^2 / 2) (Marsaglia and Tsang
/// 2000, J. Stat. Software 5(8)): layer i (1..127) is the box [0, x[i]] x [f(x[i]), f(x[i+1])], layer 0
/// the base box [0, R] x [0, f(R)] plus the tail beyond R; every layer has area kLayerArea.
struct Ziggurat {
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;
  static constexpr double kLayerArea = 9.91256303526217e-3;
  double x[kLayers + 1];
  double f[kLayers + 1];
  Ziggurat();
};

/// The tables, built once on first use (rng.cpp).
const Ziggurat& ziggurat();

/// The layer of a 64-bit draw (its low 7 bits).
inline int zigguratLayer(std::uint64_t bits) { return static_cast<int>(bits & (Ziggurat::kLayers - 1)); }

/// The signed uniform in (-1, 1) of a 64-bit draw (its top 53 bits).
inline double zigguratSignedUniform(std::uint64_t bits) {
  return static_cast<double>(static_cast<std::int64_t>(bits >> 11) - (std::int64_t{1} << 52)) * 0x1.0p-52;
}

/// A standard normal sample by the ziggurat, starting from the draw `bits`; `next_bits()` gives further
/// 64-bit draws and `uniform()` uniforms in [0, 1), both from the caller's generator. Rng::gaussian and
/// GaussianStream's slow path both run this one loop, so that they draw the same samples.
template <class NextBits, class Uniform>
double zigguratSample(std::uint64_t bits, NextBits&& next_bits, Uniform&& uniform) {
  const Ziggurat& z = ziggurat();
  for (;;) {
    const int layer = zigguratLayer(bits);
    const double u = zigguratSignedUniform(bits);
    const double v = u * z.x[layer];
    if (std::abs(v) < z.x[layer + 1]) return v;
    if (layer == 0) {
      // Tail beyond R (Marsaglia 1964): exponential proposals accepted against the normal density.
      double t;
      double e;
      do {
        t = -std::log(1.0 - uniform()) / Ziggurat::kR;
        e = -std::log(1.0 - uniform());
      } while (2.0 * e < t * t);
      return u < 0.0 ? -(Ziggurat::kR + t) : Ziggurat::kR + t;
    }
    const double y = z.f[layer] + uniform() * (z.f[layer + 1] - z.f[layer]);
    if (y < std::exp(-0.5 * v * v)) return v;
    bits = next_bits();
  }
}

}  // namespace fidpose::detail
