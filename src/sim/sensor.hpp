// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/status.hpp"

namespace fidpose {

/// How the clean scene radiance (reflectance units) becomes an 8-bit image. Applied in this order:
///
/// 1. Blur: the Gaussian PSF (blur_sigma_px) on the radiance (when supersampled, with the pixels' box;
///    RenderParams::supersample). Levels are affine and the kernel normalised, so blurring before or after
///    them is the same.
/// 2. Vignetting: the radiance r of the pixel centred at (u, v) is multiplied by
///        V(rho) = [1 / (1 + rho^2)^2 if vignetting_cos4] * (1 + vignetting_v2 rho^2 + vignetting_v4 rho^4),
///    rho^2 = ((u - cx) / fx)^2 + ((v - cy) / fy)^2 with the intrinsics of the render (distortion ignored):
///    the cos^4 law of natural vignetting (cos^4 of the chief ray's angle to the axis) times a polynomial
///    for the lens's own fall-off. Identity with the defaults. Vignetting scales the irradiance on the
///    sensor, after the PSF; V varies over hundreds of pixels, so the order hardly matters anyway.
/// 3. Levels: g = black_level + (white_level - black_level) V r, grey levels.
/// 4. Noise: g + sigma(s) n, n ~ N(0, 1), one draw per pixel in raster order, with s = max(g - black_level,
///    0) the signal above black and
///        sigma(s)^2 = noise_sigma^2 + s / gain_e_per_dn,
///    read noise plus photon (shot) noise: s grey levels are s G electrons (G = gain_e_per_dn), Poisson
///    with variance s G e^2, i.e. s / G grey levels^2. The Gaussian stands in for the Poisson law, good
///    from ~10 electrons per pixel up (below it the Poisson skew matters). gain_e_per_dn = 0: no shot noise.
///    The rounding of step 6 adds its own 1/12 grey level^2 to the measured variance.
/// 5. Full well (full_well_e > 0, needs gain_e_per_dn > 0): the noisy value is clipped at the level of a
///    full well, black_level + full_well_e / gain_e_per_dn, so saturated pixels read that level exactly.
/// 6. Rounding to nearest and clamping to 0..255.
///
/// With the defaults of the photon, full-well and vignetting members the output is that of levels, blur
/// and additive noise alone, byte for byte. A PSF other than Gaussian would slot in at step 1; motion blur
/// belongs to the clean render (Renderer::renderCleanExposure).
struct SensorParams {
  double black_level = 30.0;     ///< grey value of reflectance 0
  double white_level = 220.0;    ///< grey value of reflectance 1
  double blur_sigma_px = 0.0;    ///< Gaussian PSF standard deviation, pixels; 0 = none
  double noise_sigma = 0.0;      ///< read noise: Gaussian standard deviation, grey levels; 0 = none
  double gain_e_per_dn = 0.0;    ///< electrons per grey level, for the shot noise; 0 = no shot noise
  double full_well_e = 0.0;      ///< full-well capacity, electrons; 0 = no clipping
  bool vignetting_cos4 = false;  ///< natural (cos^4) vignetting 1 / (1 + rho^2)^2
  double vignetting_v2 = 0.0;    ///< rho^2 coefficient of the vignetting polynomial
  double vignetting_v4 = 0.0;    ///< rho^4 coefficient of the vignetting polynomial
};

/// Whether `s` applies any vignetting (cos^4 on or a polynomial coefficient non-zero).
[[nodiscard]] inline bool hasVignetting(const SensorParams& s) {
  return s.vignetting_cos4 || s.vignetting_v2 != 0.0 || s.vignetting_v4 != 0.0;
}

/// The vignetting factor V of `s` at normalised radius squared `rho2` (see SensorParams).
[[nodiscard]] double vignettingFactor(const SensorParams& s, double rho2);

/// Checks `s`: levels, polynomial coefficients finite; blur, read noise, gain, full well finite and
/// non-negative; a full well only with a gain. The failure names the offending member.
[[nodiscard]] Status validateSensorParams(const SensorParams& s);

/// Largest supported blur kernel radius, pixels (the kernel has 2 * radius + 1 taps).
inline constexpr int kMaxBlurRadius = 32;

/// Largest supported supersampling factor of the clean render (RenderParams::supersample).
inline constexpr int kMaxSupersample = 8;

/// The 1D blur kernel for `sigma_px` > 0: taps k = -r..r with r = min(ceil(4 sigma), kMaxBlurRadius), each
/// the integral of the Gaussian density over [k - 1/2, k + 1/2] (the pixel's extent), normalised to sum 1.
/// Writes 2r + 1 taps to `taps` (room for 2 kMaxBlurRadius + 1) and returns r; 0 (taps[0] = 1) when
/// sigma_px <= 0.
int gaussianKernel(double sigma_px, double* taps);

}  // namespace fidpose

namespace fidpose {

/// Separable blur of a float image (w x h, row stride `stride` elements) with the symmetric kernel `taps`
/// (2r + 1 taps), replicating edge pixels. `tmp` and `dst` are w x h images with the same stride; `dst` may
/// not alias `src`. No allocation.
void separableBlur(const float* src, int w, int h, int stride, const double* taps, int r, float* tmp,
                   float* dst);

}  // namespace fidpose
