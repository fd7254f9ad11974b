// SPDX-License-Identifier: Apache-2.0
#include "sim/gaussian_stream.hpp"

#include <cmath>

#include "sim/ziggurat.hpp"

namespace fidpose {

namespace {

using ZigguratTables = detail::Ziggurat;

const ZigguratTables& tables() { return detail::ziggurat(); }

using detail::zigguratLayer;
using detail::zigguratSignedUniform;

}  // namespace

GaussianStream::GaussianStream(std::uint64_t seed) : gen_(seed) {}

inline std::uint64_t GaussianStream::bits() { return gen_.next(); }

double GaussianStream::uniform() { return uniformUnit(bits()); }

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
  // The state lives in a local copy through the loop, so that it stays in registers (the member would go
  // through memory on every draw because of the out-of-line slow path); written back around that path.
  Xoshiro256StarStar gen = gen_;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t b = gen.next();
    const int layer = zigguratLayer(b);
    const double v = zigguratSignedUniform(b) * z.x[layer];
    if (__builtin_expect(std::abs(v) < z.x[layer + 1], 1)) {
      out[i] = static_cast<float>(v);
    } else {
      gen_ = gen;
      out[i] = static_cast<float>(slowPath(b));
      gen = gen_;
    }
  }
  gen_ = gen;
}

}  // namespace fidpose
