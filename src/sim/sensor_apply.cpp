// SPDX-License-Identifier: Apache-2.0
// Renderer::applySensor: the sensor model of sensor.hpp on the renderer's clean image.
#include "sim/renderer.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "sim/gaussian_stream.hpp"
#include "sim/supersample.hpp"

namespace fidpose {

namespace {

/// The per-pixel constants of one applySensor call, in the float arithmetic of the pixel loop.
struct PixelModel {
  float offset = 0.0f;      ///< black_level + 1/2 (the + 1/2 turns the final truncation into rounding)
  float gain = 0.0f;        ///< white_level - black_level
  float read_sigma = 0.0f;  ///< noise_sigma
  float read_var = 0.0f;    ///< noise_sigma^2
  float inv_gain_e = 0.0f;  ///< 1 / gain_e_per_dn: shot-noise variance per grey level of signal
  float clip = 255.0f;      ///< offset + full_well_e / gain_e_per_dn (or 255)
  float v2 = 0.0f;          ///< vignetting polynomial
  float v4 = 0.0f;
  bool cos4 = false;
};

inline std::uint8_t toByte(float g) {
  g = std::clamp(g, 0.0f, 255.0f);
  return static_cast<std::uint8_t>(g);  // truncation of g + 0.5: rounding to nearest
}

/// Levels and read noise only: the arithmetic of the renderer before the photon and vignetting terms,
/// kept as it was so that such sensors give the same bytes.
void levelsRow(const float* in, const float* noise, const PixelModel& m, int w, std::uint8_t* out) {
  const float offset = m.offset;
  const float gain = m.gain;
  if (noise == nullptr) {
    for (int x = 0; x < w; ++x) out[x] = toByte(offset + gain * in[x]);
    return;
  }
  const float sigma = m.read_sigma;
  for (int x = 0; x < w; ++x) {
    float g = offset + gain * in[x];
    g += sigma * noise[x];
    out[x] = toByte(g);
  }
}

/// The full model on one row: vignetting (when `rho2` is given: ((u - cx) / fx)^2 per column and
/// `row_rho2` = ((v - cy) / fy)^2), levels, read + shot noise (when `noise` is given, overwritten),
/// full-well clip. `signal` is a row of scratch. Each step a loop of its own, so each vectorises.
void sensorRow(const float* in, const float* rho2, float row_rho2, float* noise, const PixelModel& m,
               bool shot, int w, float* signal, std::uint8_t* out) {
  const float gain = m.gain;
  if (rho2 == nullptr) {
    for (int x = 0; x < w; ++x) signal[x] = gain * in[x];
  } else {
    const float v2 = m.v2;
    const float v4 = m.v4;
    if (m.cos4) {
      for (int x = 0; x < w; ++x) {
        const float r2 = rho2[x] + row_rho2;
        const float c = 1.0f + r2;
        signal[x] = gain * (in[x] * ((1.0f + r2 * (v2 + r2 * v4)) / (c * c)));
      }
    } else {
      for (int x = 0; x < w; ++x) {
        const float r2 = rho2[x] + row_rho2;
        signal[x] = gain * (in[x] * (1.0f + r2 * (v2 + r2 * v4)));
      }
    }
  }
  const float offset = m.offset;
  const float clip = m.clip;
  if (noise == nullptr) {
    for (int x = 0; x < w; ++x) out[x] = toByte(std::min(offset + signal[x], clip));
    return;
  }
  Eigen::Map<Eigen::ArrayXf> n(noise, w);
  if (shot) {
    // Eigen's packet sqrt vectorises; std::sqrt in a loop does not (errno).
    const Eigen::Map<const Eigen::ArrayXf> sig(signal, w);
    n *= (m.read_var + sig.max(0.0f) * m.inv_gain_e).sqrt();
  } else {
    n *= m.read_sigma;
  }
  for (int x = 0; x < w; ++x) out[x] = toByte(std::min(offset + signal[x] + noise[x], clip));
}

}  // namespace

void Renderer::updateBlur(double sigma_px) {
  if (blurred_version_ == clean_version_ && blurred_sigma_ == sigma_px) return;
  const int stride = cleanStride();
  if (supersample_ == 1) {
    double taps[2 * kMaxBlurRadius + 1];
    const int r = gaussianKernel(sigma_px, taps);
    separableBlur(clean_.data(), width_, height_, stride, taps, r, tmp_.data(), blurred_.data());
  } else {
    double taps[kMaxSupersampledTaps];
    int r = 0;
    const int n = supersampledKernel(sigma_px, supersample_, taps, &r);
    supersampledBlur(fine_.data(), width_, height_, supersample_, fineStride(), taps, n, r, tmp_.data(),
                     stride, blurred_.data(), stride);
  }
  blurred_version_ = clean_version_;
  ++blur_count_;
  blurred_sigma_ = sigma_px;
}

Status Renderer::applySensor(const SensorParams& sensor, std::uint64_t seed, ImageViewMut out) {
  if (!initialized_ || width_ == 0) {
    return Status::failure(StatusCode::kInvalidArgument, "nothing rendered yet");
  }
  if (!out.valid() || out.width != width_ || out.height != height_) {
    return Status::failure(StatusCode::kInvalidArgument, "output image size differs from the rendered frame");
  }
  const Status valid = validateSensorParams(sensor);
  if (!valid.ok()) return valid;
  const float* src = clean_.data();
  if (sensor.blur_sigma_px > 0.0) {
    updateBlur(sensor.blur_sigma_px);
    src = blurred_.data();
  }
  PixelModel m;
  m.offset = static_cast<float>(sensor.black_level + 0.5);
  m.gain = static_cast<float>(sensor.white_level - sensor.black_level);
  m.read_sigma = static_cast<float>(sensor.noise_sigma);
  m.read_var = static_cast<float>(sensor.noise_sigma * sensor.noise_sigma);
  const bool shot = sensor.gain_e_per_dn > 0.0;
  if (shot) m.inv_gain_e = static_cast<float>(1.0 / sensor.gain_e_per_dn);
  const bool clipped = sensor.full_well_e > 0.0;
  if (clipped) {
    m.clip = static_cast<float>(sensor.black_level + 0.5 + sensor.full_well_e / sensor.gain_e_per_dn);
  }
  const bool vignetted = hasVignetting(sensor);
  m.v2 = static_cast<float>(sensor.vignetting_v2);
  m.v4 = static_cast<float>(sensor.vignetting_v4);
  m.cos4 = sensor.vignetting_cos4;
  if (vignetted) {
    for (int x = 0; x < width_; ++x) {
      const double d = (x - camera_.cx) / camera_.fx;
      col_rho2_[x] = static_cast<float>(d * d);
    }
  }
  const bool noisy = sensor.noise_sigma > 0.0 || shot;
  const bool plain = !vignetted && !shot && !clipped;
  GaussianStream normal(seed);
  float* noise = noisy ? noise_row_.data() : nullptr;
  const float* rho2 = vignetted ? col_rho2_.data() : nullptr;
  const int stride = cleanStride();
  for (int y = 0; y < height_; ++y) {
    const float* in = src + static_cast<std::ptrdiff_t>(y) * stride;
    if (noisy) normal.fill(noise, width_);
    const double dy = (y - camera_.cy) / camera_.fy;
    const auto row_rho2 = static_cast<float>(dy * dy);
    if (plain) {
      levelsRow(in, noise, m, width_, out.row(y));
    } else {
      sensorRow(in, rho2, row_rho2, noise, m, shot, width_, signal_row_.data(), out.row(y));
    }
  }
  return Status::success();
}

}  // namespace fidpose
