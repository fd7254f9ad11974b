// SPDX-License-Identifier: Apache-2.0
#include "sim/supersample.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace fidpose {

PinholeRadtan supersampledCamera(const PinholeRadtan& camera, int k) {
  PinholeRadtan fine = camera;
  fine.width = camera.width * k;
  fine.height = camera.height * k;
  fine.fx = camera.fx * k;
  fine.fy = camera.fy * k;
  fine.cx = toSubpixel(camera.cx, k);
  fine.cy = toSubpixel(camera.cy, k);
  return fine;
}

int supersampledKernel(double sigma_px, int k, double* taps, int* r) {
  k = std::clamp(k, 1, kMaxSupersample);
  double gauss[2 * kMaxBlurRadius * kMaxSupersample + 1];
  int radius = 0;
  if (sigma_px > 0.0) {
    const double sigma_sub = sigma_px * k;
    radius = std::min(static_cast<int>(std::ceil(4.0 * sigma_sub)), kMaxBlurRadius * k);
    const bool point = sigma_sub >= kPointSampledMinSigma;
    // Integrating over the sub-pixel adds its box's variance 1/12; the narrower Gaussian keeps the total.
    const double narrowed2 = sigma_sub * sigma_sub - 1.0 / 12.0;
    if (point || narrowed2 > 0.0) {
      const double scale = point ? 0.0 : 1.0 / std::sqrt(2.0 * narrowed2);
      for (int t = -radius; t <= radius; ++t) {
        gauss[t + radius] = point ? std::exp(-0.5 * (t / sigma_sub) * (t / sigma_sub))
                                  : 0.5 * (std::erf((t + 0.5) * scale) - std::erf((t - 0.5) * scale));
      }
    } else {
      radius = 0;  // the PSF is narrower than a sub-pixel's box already
      gauss[0] = 1.0;
    }
  } else {
    gauss[0] = 1.0;
  }
  // Box of the k sub-pixels of an output pixel after the Gaussian: taps[m] = sum_j gauss[m - j] / k.
  const int n = 2 * radius + k;
  double sum = 0.0;
  for (int m = 0; m < n; ++m) {
    double s = 0.0;
    for (int j = 0; j < k; ++j) {
      const int t = m - j;
      if (t >= 0 && t <= 2 * radius) s += gauss[t];
    }
    taps[m] = s;
    sum += s;
  }
  for (int m = 0; m < n; ++m) taps[m] /= sum;
  *r = radius;
  return n;
}

void supersampledBlur(const float* src, int w, int h, int k, int src_stride, const double* taps, int n, int r,
                      float* tmp, int tmp_stride, float* dst, int dst_stride) {
  float f[kMaxSupersampledTaps];
  for (int m = 0; m < n; ++m) f[m] = static_cast<float>(taps[m]);
  const int wk = w * k;
  const int hk = h * k;
  // Horizontal pass, decimating: every sub-pixel row to w values. Interior without index clamping.
  const int x_lo = std::min((r + k - 1) / k, w);  // first x with k x - r >= 0
  const int last = wk - n + r;                    // k x <= last: the taps stay inside the row
  const int x_hi = last < 0 ? x_lo : std::max(std::min(last / k + 1, w), x_lo);
  for (int y = 0; y < hk; ++y) {
    const float* in = src + static_cast<std::ptrdiff_t>(y) * src_stride;
    float* out = tmp + static_cast<std::ptrdiff_t>(y) * tmp_stride;
    auto clamped = [&](int x) {
      float s = 0.0f;
      const int base = k * x - r;
      for (int m = 0; m < n; ++m) s += f[m] * in[std::clamp(base + m, 0, wk - 1)];
      return s;
    };
    for (int x = 0; x < x_lo; ++x) out[x] = clamped(x);
    for (int x = x_lo; x < x_hi; ++x) {
      const float* p = in + (k * x - r);
      float s = 0.0f;
      for (int m = 0; m < n; ++m) s += f[m] * p[m];
      out[x] = s;
    }
    for (int x = x_hi; x < w; ++x) out[x] = clamped(x);
  }
  // Vertical pass, decimating: whole rows at a time (vectorises).
  for (int y = 0; y < h; ++y) {
    float* out = dst + static_cast<std::ptrdiff_t>(y) * dst_stride;
    const int base = k * y - r;
    {
      const float* in = tmp + static_cast<std::ptrdiff_t>(std::clamp(base, 0, hk - 1)) * tmp_stride;
      const float c = f[0];
      for (int x = 0; x < w; ++x) out[x] = c * in[x];
    }
    for (int m = 1; m < n; ++m) {
      const float* in = tmp + static_cast<std::ptrdiff_t>(std::clamp(base + m, 0, hk - 1)) * tmp_stride;
      const float c = f[m];
      for (int x = 0; x < w; ++x) out[x] += c * in[x];
    }
  }
}

void boxDownsample(const float* src, int w, int h, int k, int src_stride, float* dst, int dst_stride) {
  const float inv = 1.0f / static_cast<float>(k * k);
  for (int y = 0; y < h; ++y) {
    float* out = dst + static_cast<std::ptrdiff_t>(y) * dst_stride;
    std::fill(out, out + w, 0.0f);
    for (int j = 0; j < k; ++j) {
      const float* in = src + static_cast<std::ptrdiff_t>(k * y + j) * src_stride;
      for (int x = 0; x < w; ++x) {
        float s = 0.0f;
        for (int i = 0; i < k; ++i) s += in[k * x + i];
        out[x] += s;
      }
    }
    for (int x = 0; x < w; ++x) out[x] *= inv;
  }
}

}  // namespace fidpose
