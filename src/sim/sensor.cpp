// SPDX-License-Identifier: Apache-2.0
#include "sim/sensor.hpp"

#include <algorithm>
#include <cmath>

namespace fidpose {

double vignettingFactor(const SensorParams& s, double rho2) {
  const double poly = 1.0 + rho2 * (s.vignetting_v2 + rho2 * s.vignetting_v4);
  if (!s.vignetting_cos4) return poly;
  const double c = 1.0 + rho2;
  return poly / (c * c);
}

Status validateSensorParams(const SensorParams& s) {
  auto bad = [](const char* what) { return Status::failure(StatusCode::kInvalidArgument, what); };
  if (!std::isfinite(s.black_level) || !std::isfinite(s.white_level)) {
    return bad("sensor black_level and white_level must be finite");
  }
  if (!(s.blur_sigma_px >= 0.0) || !std::isfinite(s.blur_sigma_px)) {
    return bad("sensor blur_sigma_px must be finite and non-negative");
  }
  if (!(s.noise_sigma >= 0.0) || !std::isfinite(s.noise_sigma)) {
    return bad("sensor noise_sigma (read noise) must be finite and non-negative");
  }
  if (!(s.gain_e_per_dn >= 0.0) || !std::isfinite(s.gain_e_per_dn)) {
    return bad("sensor gain_e_per_dn must be finite and non-negative (0 = no shot noise)");
  }
  if (!(s.full_well_e >= 0.0) || !std::isfinite(s.full_well_e)) {
    return bad("sensor full_well_e must be finite and non-negative (0 = no clipping)");
  }
  if (s.full_well_e > 0.0 && !(s.gain_e_per_dn > 0.0)) {
    return bad("sensor full_well_e needs gain_e_per_dn > 0 to give a grey level");
  }
  if (!std::isfinite(s.vignetting_v2) || !std::isfinite(s.vignetting_v4)) {
    return bad("sensor vignetting_v2 and vignetting_v4 must be finite");
  }
  return Status::success();
}

int gaussianKernel(double sigma_px, double* taps) {
  if (!(sigma_px > 0.0)) {
    taps[0] = 1.0;
    return 0;
  }
  const int r = std::min(static_cast<int>(std::ceil(4.0 * sigma_px)), kMaxBlurRadius);
  const double scale = 1.0 / (std::sqrt(2.0) * sigma_px);
  double sum = 0.0;
  for (int k = -r; k <= r; ++k) {
    // Integral of the normal density over the pixel [k - 1/2, k + 1/2].
    const double t = 0.5 * (std::erf((k + 0.5) * scale) - std::erf((k - 0.5) * scale));
    taps[k + r] = t;
    sum += t;
  }
  for (int i = 0; i <= 2 * r; ++i) taps[i] /= sum;
  return r;
}

void separableBlur(const float* src, int w, int h, int stride, const double* taps, int r, float* tmp,
                   float* dst) {
  float k[2 * kMaxBlurRadius + 1];
  for (int i = 0; i <= 2 * r; ++i) k[i] = static_cast<float>(taps[i]);
  // Horizontal pass: interior without index clamping, borders with. Each pixel is the sum
  // 0 + k[0] in[x - r] + ... + k[2r] in[x + r] taken in that order; the interior runs tap by tap over the
  // row, which keeps every pixel's order of operations (so its bits) and vectorises.
  for (int y = 0; y < h; ++y) {
    const float* in = src + static_cast<std::ptrdiff_t>(y) * stride;
    float* out = tmp + static_cast<std::ptrdiff_t>(y) * stride;
    const int x_lo = std::min(r, w);
    const int x_hi = std::max(w - r, x_lo);
    auto clamped = [&](int x) {
      float s = 0.0f;
      for (int i = -r; i <= r; ++i) s += k[i + r] * in[std::clamp(x + i, 0, w - 1)];
      return s;
    };
    for (int x = 0; x < x_lo; ++x) out[x] = clamped(x);
    std::fill(out + x_lo, out + x_hi, 0.0f);
    for (int i = -r; i <= r; ++i) {
      const float c = k[i + r];
      const float* shifted = in + i;
      for (int x = x_lo; x < x_hi; ++x) out[x] += c * shifted[x];
    }
    for (int x = x_hi; x < w; ++x) out[x] = clamped(x);
  }
  // Vertical pass: whole rows at a time (vectorises).
  for (int y = 0; y < h; ++y) {
    float* out = dst + static_cast<std::ptrdiff_t>(y) * stride;
    {
      const float* in = tmp + static_cast<std::ptrdiff_t>(std::clamp(y - r, 0, h - 1)) * stride;
      const float c = k[0];
      for (int x = 0; x < w; ++x) out[x] = c * in[x];
    }
    for (int i = -r + 1; i <= r; ++i) {
      const float* in = tmp + static_cast<std::ptrdiff_t>(std::clamp(y + i, 0, h - 1)) * stride;
      const float c = k[i + r];
      for (int x = 0; x < w; ++x) out[x] += c * in[x];
    }
  }
}

}  // namespace fidpose
