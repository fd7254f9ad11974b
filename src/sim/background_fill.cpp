// SPDX-License-Identifier: Apache-2.0
#include "sim/background_fill.hpp"

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"

namespace fidpose {

namespace {

/// Integral from 0 to t of the unit square wave that is +1 on [2m, 2m+1) and -1 on [2m+1, 2m+2).
double squareWaveIntegral(double t) {
  const double m = t - 2.0 * std::floor(0.5 * t);  // t mod 2, in [0, 2)
  return m <= 1.0 ? m : 2.0 - m;
}

/// Mean over [x - half, x + half] of the square wave of cell `cell` starting at `offset`.
double boxedSquareWave(double x, double half, double cell, double offset) {
  const double a = (x - half - offset) / cell;
  const double b = (x + half - offset) / cell;
  return cell * (squareWaveIntegral(b) - squareWaveIntegral(a)) / (2.0 * half);
}

/// Image coordinate of sub-pixel `i` of the k-times grid (exactly i for k = 1).
inline double subpixelCentre(int i, int k) { return (i + 0.5) / k - 0.5; }

/// Lattice value in [-1, 1] of node (ix, iy) of octave `octave`.
float latticeValue(std::uint64_t seed, int octave, int ix, int iy) {
  const std::uint64_t key =
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) ^ static_cast<std::uint32_t>(iy);
  const std::uint64_t h = mix64(key ^ mix64(seed + 0x1000193ull * static_cast<std::uint64_t>(octave + 1)));
  return static_cast<float>(static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0);
}

/// Quintic fade 6t^5 - 15t^4 + 10t^3: C2-continuous interpolation between lattice nodes.
inline float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

void fillValueNoise(const Background& bg, int w, int h, int k, float* img, int stride, float* scratch) {
  const int wk = w * k;
  const int hk = h * k;
  for (int y = 0; y < hk; ++y) {
    float* row = img + static_cast<std::ptrdiff_t>(y) * stride;
    std::fill(row, row + wk, 0.0f);
  }
  // Sub-pixel centres start at -(k - 1) / (2k) > -1/2: lattice columns from -1 on (index ix - ix0).
  const int ix0 = k > 1 ? -1 : 0;
  const int octaves = std::clamp(bg.octaves, 1, 8);
  double amplitude = 1.0;
  double total = 0.0;
  double spacing = std::max(bg.cell_px, 2.0);
  for (int o = 0; o < octaves && spacing >= 2.0; ++o) {
    total += amplitude;
    const double inv = 1.0 / spacing;
    const int nx = static_cast<int>(std::ceil(w * inv)) + 2 - ix0;
    float* row_a = scratch;
    float* row_b = scratch + (wk + 4);
    bool cached = false;
    int cached_iy = 0;
    for (int y = 0; y < hk; ++y) {
      const double gy = subpixelCentre(y, k) * inv;
      const int iy = static_cast<int>(std::floor(gy));
      if (!cached || iy != cached_iy) {
        for (int i = 0; i < nx; ++i) {
          row_a[i] = latticeValue(bg.seed, o, ix0 + i, iy);
          row_b[i] = latticeValue(bg.seed, o, ix0 + i, iy + 1);
        }
        cached = true;
        cached_iy = iy;
      }
      const float ty = fade(static_cast<float>(gy - iy));
      const auto amp = static_cast<float>(amplitude);
      float* row = img + static_cast<std::ptrdiff_t>(y) * stride;
      for (int x = 0; x < wk; ++x) {
        const double gx = subpixelCentre(x, k) * inv;
        const int ix = static_cast<int>(std::floor(gx));
        const float tx = fade(static_cast<float>(gx - ix));
        const int i = ix - ix0;
        const float top = row_a[i] + tx * (row_a[i + 1] - row_a[i]);
        const float bottom = row_b[i] + tx * (row_b[i + 1] - row_b[i]);
        row[x] += amp * (top + ty * (bottom - top));
      }
    }
    amplitude *= 0.5;
    spacing *= 0.5;
  }
  const auto gain = static_cast<float>(bg.b / total);
  const auto base = static_cast<float>(bg.a);
  for (int y = 0; y < hk; ++y) {
    float* row = img + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < wk; ++x) row[x] = base + gain * row[x];
  }
}

}  // namespace

void fillBackground(const Background& bg, int w, int h, int k, float* img, int stride, float* scratch) {
  const int wk = w * k;
  const int hk = h * k;
  switch (bg.kind) {
    case BackgroundKind::kUniform:
      for (int y = 0; y < hk; ++y) {
        float* row = img + static_cast<std::ptrdiff_t>(y) * stride;
        std::fill(row, row + wk, static_cast<float>(bg.a));
      }
      return;
    case BackgroundKind::kLinearGradient: {
      // The mean of a linear function over the pixel square is its value at the centre.
      const double gx = bg.slope_per_px * std::cos(bg.angle_rad);
      const double gy = bg.slope_per_px * std::sin(bg.angle_rad);
      const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
      for (int y = 0; y < hk; ++y) {
        float* row = img + static_cast<std::ptrdiff_t>(y) * stride;
        const double row_value = bg.a + gy * (subpixelCentre(y, k) - cy);
        for (int x = 0; x < wk; ++x)
          row[x] = static_cast<float>(row_value + gx * (subpixelCentre(x, k) - cx));
      }
      return;
    }
    case BackgroundKind::kCheckerboard: {
      // checker(x, y) = sx(x) sy(y) with square waves sx, sy; the pixel mean of a separable product is the
      // product of the 1D means, exactly.
      const double cell = std::max(bg.cell_px, 1e-3);
      const double mid = 0.5 * (bg.a + bg.b);
      const double half = 0.5 * (bg.a - bg.b);
      const double box = 0.5 / k;  // half side of a (sub-)pixel
      float* col = scratch;        // per-column factor
      for (int x = 0; x < wk; ++x) {
        col[x] = static_cast<float>(boxedSquareWave(subpixelCentre(x, k), box, cell, bg.offset_px[0]));
      }
      for (int y = 0; y < hk; ++y) {
        const double fy = half * boxedSquareWave(subpixelCentre(y, k), box, cell, bg.offset_px[1]);
        float* row = img + static_cast<std::ptrdiff_t>(y) * stride;
        for (int x = 0; x < wk; ++x) row[x] = static_cast<float>(mid + fy * col[x]);
      }
      return;
    }
    case BackgroundKind::kValueNoise: fillValueNoise(bg, w, h, k, img, stride, scratch); return;
  }
}

}  // namespace fidpose
