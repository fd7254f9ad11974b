// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <random>

#include <Eigen/Core>

#include "camera/camera_model.hpp"

namespace fidpose::test {

/// Radial-tangential cameras with 4, 5 and 8 coefficients, moderate distortion, 1280 x 960.
inline CameraModel radTanCamera(int n) {
  const double k[8] = {-0.28, 0.09, 0.0012, -0.0007, -0.012, 0.02, -0.004, 0.0015};
  return CameraModel::radTan(1280, 960, 1010.5, 1008.25, 641.3, 478.9, std::span<const double>(k, n));
}

/// A fisheye camera (Kannala–Brandt) with realistic coefficients, monotonic up to theta = 90 degrees.
inline CameraModel fisheyeCamera() {
  const double k[4] = {-0.013, 0.021, -0.0095, 0.0018};
  return CameraModel::fisheye(1280, 1024, 402.1, 401.7, 639.8, 511.2, k);
}

/// A random camera-frame point in front of the camera, at most `max_angle` radians off the optical axis.
inline Eigen::Vector3d randomPoint(std::mt19937_64& gen, double max_angle) {
  std::uniform_real_distribution<double> angle(0.0, max_angle), azimuth(-3.14159, 3.14159), depth(0.1, 30.0);
  const double t = angle(gen), a = azimuth(gen), d = depth(gen);
  return d * Eigen::Vector3d(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
}

}  // namespace fidpose::test
