#pragma once

// Internal to the sim module (rng.cpp, gaussian_stream.cpp): the ziggurat tables of Rng::gaussian and the
// xoshiro rotation, defined once so that GaussianStream draws exactly what Rng draws.

#include <cstdint>

namespace fidpose::sim::detail {

inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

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

}  // namespace fidpose::sim::detail
