// SPDX-License-Identifier: Apache-2.0
#include "camera/distortion_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "camera/fisheye_distortion.hpp"

namespace fidpose {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;
/// Fine steps of the radial scan, from the centre to twice the corner's radius.
constexpr int kRadialSteps = 4000;
/// How far the radial scan looks for the corner's distorted radius, in corner radii (radtan).
constexpr double kRadialReach = 1000.0;
/// Pixels sampled along each edge of the image (corners included).
constexpr int kEdgeSamples = 33;

/// Appends the coefficients that are not zero ("k1 = -50, p2 = 0.001") to `text` (capacity `size`).
void appendCoefficients(const CameraModel& camera, char* text, std::size_t size) {
  static constexpr const char* kRadTanNames[CameraModel::kMaxCoefficients] = {"k1", "k2", "p1", "p2",
                                                                              "k3", "k4", "k5", "k6"};
  static constexpr const char* kFisheyeNames[4] = {"k1", "k2", "k3", "k4"};
  const std::span<const double> k = camera.coefficients();
  bool first = true;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (k[i] == 0.0) continue;
    const char* name = camera.lens() == LensModel::kFisheye ? kFisheyeNames[i] : kRadTanNames[i];
    const std::size_t used = std::strlen(text);
    if (used + 1 >= size) return;
    std::snprintf(text + used, size - used, "%s%s = %g", first ? "; " : ", ", name, k[i]);
    first = false;
  }
}

[[gnu::format(printf, 2, 3)]] DistortionInvertibility refuse(const CameraModel& camera, const char* format,
                                                             ...) {
  DistortionInvertibility out;
  out.ok = false;
  va_list args;
  va_start(args, format);
  std::vsnprintf(out.text, sizeof out.text, format, args);
  va_end(args);
  appendCoefficients(camera, out.text, sizeof out.text - 1);
  const std::size_t used = std::strlen(out.text);
  if (used + 1 < sizeof out.text) std::snprintf(out.text + used, sizeof out.text - used, ")");
  return out;
}

/// The radial distortion of the model: distorted radius at radius `r` (undistorted normalised radius for
/// radtan, the angle theta for the fisheye) and its derivative; false where the rational denominator is not
/// positive (a pole) or a value is not finite.
bool radialMap(const CameraModel& camera, double r, double* f, double* df) {
  const std::span<const double> c = camera.coefficients();
  double k[CameraModel::kMaxCoefficients] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::copy(c.begin(), c.end(), k);
  if (camera.lens() == LensModel::kFisheye) {
    const double kk[4] = {k[0], k[1], k[2], k[3]};
    *f = fisheyeThetaD(kk, r, df);
    return std::isfinite(*f) && std::isfinite(*df);
  }
  const double k1 = k[0], k2 = k[1], k3 = k[4], k4 = k[5], k5 = k[6], k6 = k[7];
  const double r2 = r * r;
  const double num = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double den = 1.0 + r2 * (k4 + r2 * (k5 + r2 * k6));
  if (!(den > 0.0)) return false;
  const double dnum = 2.0 * r * (k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2));  // d num / d r
  const double dden = 2.0 * r * (k4 + r2 * (2.0 * k5 + 3.0 * k6 * r2));  // d den / d r
  const double radial = num / den;
  *f = r * radial;
  *df = radial + r * (dnum * den - num * dden) / (den * den);
  return std::isfinite(*f) && std::isfinite(*df);
}

}  // namespace

DistortionInvertibility checkDistortionInvertible(const CameraModel& camera) {
  if (!camera.hasDistortion()) return {};
  const double w = camera.width(), h = camera.height();
  // The image's farthest corner, in normalised distorted coordinates (pixel centres at the corners).
  double corner = 0.0;
  for (const double u : {0.0, w - 1.0}) {
    for (const double v : {0.0, h - 1.0}) {
      corner = std::max(corner, std::hypot((u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy()));
    }
  }
  const bool fisheye = camera.lens() == LensModel::kFisheye;
  // Radial scan: the distorted radius must rise until it covers the corner's. Without distortion it is
  // reached at r = corner; strong barrel or rational distortion reaches it much later (its radius may
  // approach an asymptote), so after fine steps up to twice the corner's radius the steps grow
  // geometrically, up to kRadialReach times it (fisheye: up to 90 degrees).
  const double base = std::max(corner, 1e-6);
  const double r_end = fisheye ? kHalfPi : kRadialReach * base;
  const double fine = (fisheye ? std::min(2.0 * base, kHalfPi) : 2.0 * base) / kRadialSteps;
  double f_max = 0.0;
  for (double r = fine, last = 0.0; last < r_end; r = r < 2.0 * base ? r + fine : r * 1.005) {
    r = std::min(r, r_end);
    last = r;
    double f = 0.0, df = 0.0;
    if (!radialMap(camera, r, &f, &df)) {
      return refuse(camera,
                    "not invertible over the image (the radial map has a pole or overflows at r = %.3g, "
                    "inside the image's corner radius %.3g",
                    r, corner);
    }
    if (!(df > 0.0)) {
      return refuse(camera,
                    "not invertible over the image (the radial map folds at r = %.3g, distorted radius %.3g, "
                    "inside the image's corner radius %.3g",
                    r, f_max, corner);
    }
    f_max = std::max(f_max, f);
    if (f_max >= corner) break;
  }
  if (!fisheye && f_max < corner) {
    return refuse(
        camera,
        "not invertible over the image (the distorted radius reaches only %.3g by r = %.3g, short of "
        "the image's corner radius %.3g",
        f_max, r_end, corner);
  }
  // Undistortion along the border, corners included (fisheye: only pixels within 90 degrees).
  for (int edge = 0; edge < 4; ++edge) {
    for (int s = 0; s < kEdgeSamples; ++s) {
      const double t = static_cast<double>(s) / (kEdgeSamples - 1);
      const double u = edge == 0   ? t * (w - 1.0)
                       : edge == 1 ? w - 1.0
                       : edge == 2 ? (1.0 - t) * (w - 1.0)
                                   : 0.0;
      const double v = edge == 0   ? 0.0
                       : edge == 1 ? t * (h - 1.0)
                       : edge == 2 ? h - 1.0
                                   : (1.0 - t) * (h - 1.0);
      const double rd = std::hypot((u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy());
      if (fisheye && rd >= f_max) continue;
      Eigen::Vector3d ray;
      if (!camera.unproject(Eigen::Vector2d(u, v), &ray)) {
        return refuse(camera,
                      "not invertible over the image (undistortion does not converge at pixel (%.0f, %.0f), "
                      "normalised radius %.3g",
                      u, v, rd);
      }
    }
  }
  return {};
}

}  // namespace fidpose
