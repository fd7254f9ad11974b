// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "camera/pinhole_radtan.hpp"
#include "sim/sensor.hpp"

namespace fidpose {

/// Supersampled image formation: the clean image is drawn on a grid k times finer in each direction,
/// blurred there by the continuous PSF and each k x k block averaged into one output pixel (the pixel's
/// box integration). For a straight edge the output is then (box * PSF * step)(u), a function of the pixel
/// centre's distance u to the edge alone, up to O(1/k^2); blurring the already box-sampled image instead
/// leaves a dependence on the edge's sub-pixel phase.
///
/// Sub-pixel (i, j) of the k-times grid sits at output coordinate ((i + 1/2)/k - 1/2, (j + 1/2)/k - 1/2)
/// (OpenCV convention on both grids): the k x k sub-pixels of output pixel (x, y) are i = k x .. k x + k - 1.
///
///     const PinholeRadtan fine = supersampledCamera(cam, 4);   // draw with this camera
///     double taps[kMaxSupersampledTaps];
///     int r = 0;
///     const int n = supersampledKernel(0.6, 4, taps, &r);
///     supersampledBlur(fine_img, w, h, 4, fine_stride, taps, n, r, tmp, stride, out, stride);

/// Room for the taps of supersampledKernel.
inline constexpr int kMaxSupersampledTaps = 2 * kMaxBlurRadius * kMaxSupersample + kMaxSupersample;

/// Sub-pixel width of the Gaussian (sigma_px * k) from which its taps are point samples of the density;
/// below it they are integrals over each sub-pixel (of a Gaussian narrowed to keep the variance).
inline constexpr double kPointSampledMinSigma = 1.5;

/// The camera that draws the k-times grid of `camera`: image k width x k height, focal lengths k fx, k fy,
/// principal point ((cx + 1/2) k - 1/2, (cy + 1/2) k - 1/2). Distortion is unchanged (it acts on
/// normalised coordinates).
PinholeRadtan supersampledCamera(const PinholeRadtan& camera, int k);

/// A point of the output image (pixels) in the coordinates of its k-times grid: (p + 1/2) k - 1/2.
inline double toSubpixel(double p, int k) { return (p + 0.5) * k - 0.5; }

/// The 1D filter from a k-times supersampled row to output pixels: the Gaussian of `sigma_px` (output
/// pixels, sigma_px k sub-pixels) on the sub-pixel grid, then the mean of each output pixel's k sub-pixels.
/// Output pixel x is sum_m taps[m] in[k x - r + m], m = 0..n-1, for the returned n = 2 R + k with
/// R = min(ceil(4 sigma_px k), kMaxBlurRadius k) and *r = R. The Gaussian's sub-pixel taps are point
/// samples of the density when sigma_px k >= kPointSampledMinSigma, otherwise integrals over each
/// sub-pixel of the Gaussian of variance (sigma_px k)^2 - 1/12 (a single tap when that is <= 0); either
/// way, with the sub-pixels' own box, the filter's variance is sigma_px^2 + 1/12 px^2, that of
/// PSF * pixel box. Normalised to sum 1. sigma_px <= 0 gives the plain box (n = k, r = 0). `taps` has
/// room for kMaxSupersampledTaps; 1 <= k <= kMaxSupersample.
int supersampledKernel(double sigma_px, int k, double* taps, int* r);

/// Blurs and box-integrates the k-times supersampled float image `src` ((w k) x (h k), row stride
/// `src_stride` elements) into the w x h image `dst` (stride `dst_stride`) with the separable filter of
/// supersampledKernel (n taps, offset r) along both axes, replicating edge sub-pixels. `tmp` holds
/// w x (h k) floats with row stride `tmp_stride`. No allocation.
void supersampledBlur(const float* src, int w, int h, int k, int src_stride, const double* taps, int n, int r,
                      float* tmp, int tmp_stride, float* dst, int dst_stride);

/// The mean of each k x k block of the (w k) x (h k) image `src` into the w x h image `dst`: the area
/// average over the output pixel (exact for an area-sampled `src`). No allocation.
void boxDownsample(const float* src, int w, int h, int k, int src_stride, float* dst, int dst_stride);

}  // namespace fidpose
