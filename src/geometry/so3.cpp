// SPDX-License-Identifier: Apache-2.0
#include "geometry/so3.hpp"

#include <cmath>

#include "geometry/rotation_conversions.hpp"

namespace fidpose {

namespace {

// Below this angle (radians) the trigonometric coefficients are replaced by their Taylor series: the
// truncation error of the series used is below 1e-17 there, while the closed forms lose digits.
constexpr double kSmallAngle = 1e-4;

}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d expSO3(const Eigen::Vector3d& rotation_vector) {
  const double t2 = rotation_vector.squaredNorm();
  const double t = std::sqrt(t2);
  double a;  // sin(t)/t
  double b;  // (1 - cos(t))/t^2
  if (t < kSmallAngle) {
    a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  } else {
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  const Eigen::Matrix3d K = skew(rotation_vector);
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  Eigen::Vector4d q = quaternionWxyzFromRotation(R);
  if (q[0] < 0.0) q = -q;  // the rotation with angle in [0, pi]
  const Eigen::Vector3d v = q.tail<3>();
  const double s = v.norm();
  if (s < 1e-12) {
    // angle = 2 atan2(s, w) ~= 2 s / w: the vector is 2 v / w to first order (w ~ 1 here).
    return (2.0 / q[0]) * v;
  }
  const double angle = 2.0 * std::atan2(s, q[0]);
  return (angle / s) * v;
}

Eigen::Matrix3d leftJacobianSO3(const Eigen::Vector3d& rotation_vector) {
  const double t2 = rotation_vector.squaredNorm();
  const double t = std::sqrt(t2);
  double b;  // (1 - cos t)/t^2
  double c;  // (t - sin t)/t^3
  if (t < kSmallAngle) {
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    c = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  } else {
    b = (1.0 - std::cos(t)) / t2;
    c = (t - std::sin(t)) / (t2 * t);
  }
  const Eigen::Matrix3d K = skew(rotation_vector);
  return Eigen::Matrix3d::Identity() + b * K + c * K * K;
}

Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& rotation_vector) {
  return leftJacobianSO3(-rotation_vector);
}

Eigen::Matrix3d leftJacobianInverseSO3(const Eigen::Vector3d& rotation_vector) {
  const double t2 = rotation_vector.squaredNorm();
  const double t = std::sqrt(t2);
  double d;  // 1/t^2 - (1 + cos t)/(2 t sin t)
  if (t < kSmallAngle) {
    d = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    d = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  const Eigen::Matrix3d K = skew(rotation_vector);
  return Eigen::Matrix3d::Identity() - 0.5 * K + d * K * K;
}

Eigen::Matrix3d rightJacobianInverseSO3(const Eigen::Vector3d& rotation_vector) {
  return leftJacobianInverseSO3(-rotation_vector);
}

double rotationAngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return logSO3(R_a * R_b.transpose()).norm();
}

}  // namespace fidpose
