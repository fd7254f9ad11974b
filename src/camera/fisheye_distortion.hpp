// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace fidpose {

/// The fisheye (Kannala–Brandt, equidistant polynomial) distortion of OpenCV's cv::fisheye applied to
/// normalised coordinates (a, b) = (X/Z, Y/Z) of a point in front of the camera.
///
/// `k` holds k1 k2 k3 k4. With r = sqrt(a^2 + b^2) and theta = atan(r), the angle from the optical axis:
///
///     theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
///     x' = (theta_d / r) a,   y' = (theta_d / r) b
///
/// (OpenCV's fisheye documentation; Kannala and Brandt, IEEE TPAMI 28(8), 2006). Returns (x', y'); when
/// `J` is set, also d(x', y') / d(a, b). Exact at r = 0 (where theta_d / r -> 1).
Eigen::Vector2d fisheyeDistort(const double (&k)[4], const Eigen::Vector2d& ab, Eigen::Matrix2d* J = nullptr);

/// The polynomial theta_d(theta) above and, when `derivative` is set, d theta_d / d theta.
double fisheyeThetaD(const double (&k)[4], double theta, double* derivative = nullptr);

/// The unit ray of the camera frame whose fisheye-distorted normalised coordinates are `xy_distorted`:
/// solves theta_d(theta) = |xy_distorted| by Newton iteration (at most `max_iterations` steps).
/// True when the solution matches to 1e-12 rad, lies in front of the camera (theta < pi/2) and the
/// polynomial increases there (the model is one-to-one). `ray` always receives the last estimate.
bool fisheyeUndistortToRay(const double (&k)[4], const Eigen::Vector2d& xy_distorted, Eigen::Vector3d* ray,
                           int max_iterations);

}  // namespace fidpose
