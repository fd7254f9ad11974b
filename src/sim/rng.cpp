// SPDX-License-Identifier: Apache-2.0
#include "sim/rng.hpp"

#include <cmath>

#include "sim/ziggurat.hpp"

namespace fidpose {

namespace detail {

Ziggurat::Ziggurat() {
  x[0] = kLayerArea / std::exp(-0.5 * kR * kR);
  x[1] = kR;
  for (int i = 1; i < kLayers - 1; ++i) {
    const double fi = std::exp(-0.5 * x[i] * x[i]);
    x[i + 1] = std::sqrt(-2.0 * std::log(fi + kLayerArea / x[i]));
  }
  x[kLayers] = 0.0;
  for (int i = 0; i <= kLayers; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
}

const Ziggurat& ziggurat() {
  static const Ziggurat z;
  return z;
}

}  // namespace detail

std::uint32_t Rng::below(std::uint32_t n) {
  // Lemire's multiply-and-reject: unbiased and division-free in the common case.
  std::uint64_t m = static_cast<std::uint64_t>(static_cast<std::uint32_t>(next() >> 32)) * n;
  auto low = static_cast<std::uint32_t>(m);
  if (low < n) {
    const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
    while (low < threshold) {
      m = static_cast<std::uint64_t>(static_cast<std::uint32_t>(next() >> 32)) * n;
      low = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::uint32_t>(m >> 32);
}

double Rng::gaussian() {
  return detail::zigguratSample(
      next(), [this] { return next(); }, [this] { return uniform(); });
}

}  // namespace fidpose
