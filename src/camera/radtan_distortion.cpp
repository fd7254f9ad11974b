// SPDX-License-Identifier: Apache-2.0
#include "camera/radtan_distortion.hpp"

#include <cmath>

#include <Eigen/LU>

namespace fidpose {

Eigen::Vector2d radtanDistort(const double (&k)[8], const Eigen::Vector2d& xy, Eigen::Matrix2d* J) {
  const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3], k3 = k[4], k4 = k[5], k5 = k[6], k6 = k[7];
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double num = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double den = 1.0 + r2 * (k4 + r2 * (k5 + r2 * k6));
  const double radial = num / den;
  const Eigen::Vector2d out(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (J != nullptr) {
    const double dnum = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);  // d num / d r^2
    const double dden = k4 + r2 * (2.0 * k5 + 3.0 * k6 * r2);  // d den / d r^2
    const double dradial = (dnum * den - num * dden) / (den * den);
    const double cross_term = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
    (*J)(0, 1) = cross_term;
    (*J)(1, 0) = cross_term;
    (*J)(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return out;
}

bool radtanUndistort(const double (&k)[8], const Eigen::Vector2d& xy_distorted, Eigen::Vector2d* xy,
                     int max_iterations) {
  constexpr double kStopTolerance = 1e-14;
  constexpr double kAcceptTolerance = 1e-12;
  constexpr int kMaxHalvings = 30;
  const double scale = 1.0 + xy_distorted.lpNorm<Eigen::Infinity>();
  Eigen::Vector2d x = xy_distorted;
  Eigen::Matrix2d J;
  Eigen::Vector2d residual = radtanDistort(k, x, &J) - xy_distorted;
  double residual_norm = residual.lpNorm<Eigen::Infinity>();
  for (int it = 0; it < max_iterations && residual_norm > kStopTolerance * scale; ++it) {
    const double det = J.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-300) break;
    const Eigen::Vector2d step = J.inverse() * residual;
    // Halve the Newton step while it does not reduce the residual: keeps strong distortion from
    // throwing the estimate past the fold of the model.
    double t = 1.0;
    bool improved = false;
    for (int h = 0; h < kMaxHalvings; ++h, t *= 0.5) {
      const Eigen::Vector2d candidate = x - t * step;
      Eigen::Matrix2d J_candidate;
      const Eigen::Vector2d r_candidate = radtanDistort(k, candidate, &J_candidate) - xy_distorted;
      const double n_candidate = r_candidate.lpNorm<Eigen::Infinity>();
      if (std::isfinite(n_candidate) && n_candidate < residual_norm) {
        x = candidate;
        J = J_candidate;
        residual = r_candidate;
        residual_norm = n_candidate;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  *xy = x;
  return std::isfinite(residual_norm) && residual_norm <= kAcceptTolerance * scale && J.determinant() > 0.0;
}

}  // namespace fidpose
