// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace fidpose {

/// OpenCV's rational radial-tangential distortion of normalised coordinates (x, y) = (X/Z, Y/Z).
///
/// `k` holds k1 k2 p1 p2 k3 k4 k5 k6 in OpenCV's order (unused ones zero). With r^2 = x^2 + y^2:
///
///     radial = (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
///     x' = x radial + 2 p1 x y + p2 (r^2 + 2 x^2)
///     y' = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y
///
/// (OpenCV's calib3d documentation). Returns (x', y'); when `J` is set, also d(x', y') / d(x, y).
Eigen::Vector2d radtanDistort(const double (&k)[8], const Eigen::Vector2d& xy, Eigen::Matrix2d* J = nullptr);

/// Inverts radtanDistort by damped Newton iteration (at most `max_iterations` steps) from xy = xy_distorted.
/// True when the distortion of the estimate matches `xy_distorted` to 1e-12 (normalised units) and the
/// model is locally one-to-one there (positive Jacobian determinant, so a root past the point where strong
/// barrel distortion folds back is refused). `xy` always receives the last estimate.
bool radtanUndistort(const double (&k)[8], const Eigen::Vector2d& xy_distorted, Eigen::Vector2d* xy,
                     int max_iterations);

}  // namespace fidpose
