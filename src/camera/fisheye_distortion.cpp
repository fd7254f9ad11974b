// SPDX-License-Identifier: Apache-2.0
#include "camera/fisheye_distortion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fidpose {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;
/// Below this normalised radius theta_d / r and its derivative use their Taylor series about r = 0: the
/// direct quotients lose all precision there, the series' first neglected term is O(r^4) < 1e-32.
constexpr double kSeriesRadius = 1e-8;

}  // namespace

double fisheyeThetaD(const double (&k)[4], double theta, double* derivative) {
  const double t2 = theta * theta;
  const double poly = 1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3])));
  if (derivative != nullptr) {
    *derivative = 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
  }
  return theta * poly;
}

Eigen::Vector2d fisheyeDistort(const double (&k)[4], const Eigen::Vector2d& ab, Eigen::Matrix2d* J) {
  const double r2 = ab.squaredNorm();
  const double r = std::sqrt(r2);
  double s = 0.0;          // theta_d / r
  double ds_over_r = 0.0;  // (d s / d r) / r
  if (r < kSeriesRadius) {
    // theta_d(atan r) / r = 1 + (k1 - 1/3) r^2 + O(r^4).
    s = 1.0 + (k[0] - 1.0 / 3.0) * r2;
    ds_over_r = 2.0 * (k[0] - 1.0 / 3.0);
  } else {
    const double theta = std::atan(r);
    double dthetad_dtheta = 0.0;
    const double theta_d = fisheyeThetaD(k, theta, &dthetad_dtheta);
    s = theta_d / r;
    const double dtheta_dr = 1.0 / (1.0 + r2);
    ds_over_r = (dthetad_dtheta * dtheta_dr * r - theta_d) / (r2 * r);
  }
  if (J != nullptr) {
    // d(s a) / d(a, b) = s I + (ds/dr / r) [a b]^T [a b].
    *J = s * Eigen::Matrix2d::Identity() + ds_over_r * (ab * ab.transpose());
  }
  return s * ab;
}

bool fisheyeUndistortToRay(const double (&k)[4], const Eigen::Vector2d& xy_distorted, Eigen::Vector3d* ray,
                           int max_iterations) {
  constexpr double kStopTolerance = 1e-15;
  constexpr double kAcceptTolerance = 1e-12;
  const double theta_d = xy_distorted.norm();
  if (!std::isfinite(theta_d)) {
    *ray = Eigen::Vector3d::UnitZ();
    return false;
  }
  if (theta_d == 0.0) {
    *ray = Eigen::Vector3d::UnitZ();
    return true;
  }
  // Newton on theta_d(theta) = theta_d from theta = theta_d (exact without distortion).
  double theta = std::min(theta_d, kHalfPi);
  double derivative = 1.0;
  double residual = fisheyeThetaD(k, theta, &derivative) - theta_d;
  for (int it = 0; it < max_iterations && std::abs(residual) > kStopTolerance * (1.0 + theta_d); ++it) {
    if (!(std::abs(derivative) > 1e-300)) break;
    theta -= residual / derivative;
    // Outside [0, pi) the ray cannot be in front of the camera, and the iteration has diverged.
    if (!(theta >= 0.0 && theta < 2.0 * kHalfPi)) break;
    residual = fisheyeThetaD(k, theta, &derivative) - theta_d;
  }
  const double sin_over_rd = std::sin(theta) / theta_d;
  *ray = Eigen::Vector3d(sin_over_rd * xy_distorted.x(), sin_over_rd * xy_distorted.y(), std::cos(theta));
  return std::isfinite(residual) && std::abs(residual) <= kAcceptTolerance * (1.0 + theta_d) &&
         theta >= 0.0 && theta < kHalfPi && derivative > 0.0 && ray->allFinite();
}

}  // namespace fidpose
