// SPDX-License-Identifier: Apache-2.0
#include "sim/rng.hpp"

#include <cmath>

#include "sim/ziggurat.hpp"

namespace fidpose::sim {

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

using detail::rotl;

std::uint64_t splitMix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  return mix64(state);
}

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void Rng::reseed(std::uint64_t seed) {
  std::uint64_t sm = seed;
  for (std::uint64_t& s : s_) s = splitMix64(sm);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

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

}  // namespace fidpose::sim
