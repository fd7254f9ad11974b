// SPDX-License-Identifier: Apache-2.0
#include "sim/gaussian_stream.hpp"

#include <cmath>

#include "sim/rng.hpp"
#include "sim/ziggurat.hpp"

namespace fidpose::sim {

namespace {

using detail::rotl;
using ZigguratTables = detail::Ziggurat;

const ZigguratTables& tables() { return detail::ziggurat(); }

using detail::zigguratLayer;
using detail::zigguratSignedUniform;

}  // namespace

GaussianStream::GaussianStream(std::uint64_t seed) {
  std::uint64_t sm = seed;
  for (std::uint64_t& s : s_) s = splitMix64(sm);
}

inline std::uint64_t GaussianStream::bits() {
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

double GaussianStream::uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }

double GaussianStream::slowPath(std::uint64_t b) {
  // Rng::gaussian's loop from the point where the first draw `b` missed its layer's box.
  return detail::zigguratSample(
      b, [this] { return bits(); }, [this] { return uniform(); });
}

double GaussianStream::next() {
  const ZigguratTables& z = tables();
  const std::uint64_t b = bits();
  const int layer = zigguratLayer(b);
  const double v = zigguratSignedUniform(b) * z.x[layer];
  if (std::abs(v) < z.x[layer + 1]) return v;
  return slowPath(b);
}

void GaussianStream::fill(float* out, int n) {
  const ZigguratTables& z = tables();
  // The state lives in locals through the loop, so that it stays in registers (the members would go
  // through memory on every draw because of the out-of-line slow path); written back around that path.
  std::uint64_t s0 = s_[0], s1 = s_[1], s2 = s_[2], s3 = s_[3];
  for (int i = 0; i < n; ++i) {
    const std::uint64_t b = rotl(s1 * 5, 7) * 9;
    const std::uint64_t t = s1 << 17;
    s2 ^= s0;
    s3 ^= s1;
    s1 ^= s2;
    s0 ^= s3;
    s2 ^= t;
    s3 = rotl(s3, 45);
    const int layer = zigguratLayer(b);
    const double v = zigguratSignedUniform(b) * z.x[layer];
    if (__builtin_expect(std::abs(v) < z.x[layer + 1], 1)) {
      out[i] = static_cast<float>(v);
    } else {
      s_[0] = s0, s_[1] = s1, s_[2] = s2, s_[3] = s3;
      out[i] = static_cast<float>(slowPath(b));
      s0 = s_[0], s1 = s_[1], s2 = s_[2], s3 = s_[3];
    }
  }
  s_[0] = s0, s_[1] = s1, s_[2] = s2, s_[3] = s3;
}

}  // namespace fidpose::sim
