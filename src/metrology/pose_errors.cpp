// SPDX-License-Identifier: Apache-2.0
#include "metrology/pose_errors.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "geometry/pose_error.hpp"
#include "geometry/rotation_conversions.hpp"
#include "geometry/so3.hpp"

namespace fidpose {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
// Smallest eigenvalue of a covariance, relative to its largest, below which its inverse is not trusted.
constexpr double kMinRelativeEigenvalue = 1e-12;
}  // namespace

double wrapAngle(double angle_rad) {
  // std::remainder gives [-pi, pi]; the half-open interval keeps +pi.
  double r = std::remainder(angle_rad, kTwoPi);
  if (r <= -kPi) r += kTwoPi;
  return r;
}

Eigen::Vector3d eulerZyxVector(const Eigen::Matrix3d& R) {
  const EulerZyx e = eulerZyxFromRotation(R);
  return {e.roll_x, e.pitch_y, e.yaw_z};
}

PoseErrors comparePoses(const Pose& T_true, const Pose& T_est) {
  PoseErrors out;
  out.position_error_m = T_est.translation() - T_true.translation();
  out.position_error_norm_m = out.position_error_m.norm();
  const Eigen::Vector3d euler_est = eulerZyxVector(T_est.linear());
  const Eigen::Vector3d euler_true = eulerZyxVector(T_true.linear());
  for (int i = 0; i < 3; ++i) out.euler_error_rad[i] = wrapAngle(euler_est[i] - euler_true[i]);
  out.rotation_angle_rad = rotationAngleBetween(T_est.linear(), T_true.linear());
  out.error = poseError(T_true, T_est);
  return out;
}

CovarianceCheck checkCovariance(const Vector6d& error, const Matrix6d& covariance) {
  CovarianceCheck out;
  for (int i = 0; i < 6; ++i) {
    const double variance = covariance(i, i);
    if (std::isfinite(variance) && variance > 0.0 && std::isfinite(error[i])) {
      out.inside_95_interval[static_cast<std::size_t>(i)] =
          std::abs(error[i]) <= kNormal95 * std::sqrt(variance);
    }
  }
  if (!covariance.allFinite() || !error.allFinite()) return out;
  const double scale = covariance.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || (covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    return out;
  // Through the eigen decomposition rather than a Cholesky factor: a nearly singular covariance passes a
  // Cholesky factorisation with tiny pivots and gives a meaningless, huge NEES.
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (covariance + covariance.transpose()));
  if (eig.info() != Eigen::Success) return out;
  const Vector6d lambda = eig.eigenvalues();  // ascending
  if (!(lambda[5] > 0.0) || lambda[0] <= kMinRelativeEigenvalue * lambda[5]) return out;
  const Vector6d projected = eig.eigenvectors().transpose() * error;
  const double nees = (projected.array().square() / lambda.array()).sum();
  out.nees = nees;
  out.inside_95_ellipsoid = nees <= kChiSquare6Dof95;
  return out;
}

std::optional<Eigen::Matrix3d> eulerZyxJacobian(const Eigen::Matrix3d& R) {
  const EulerZyx e = eulerZyxFromRotation(R);
  const double cp = std::cos(e.pitch_y), sp = std::sin(e.pitch_y);
  if (std::abs(cp) < 1e-9) return std::nullopt;
  const double cy = std::cos(e.yaw_z), sy = std::sin(e.yaw_z);
  // Angular velocity in the parent frame of R = Rz(yaw) Ry(pitch) Rx(roll):
  //   w = roll' Rz Ry x + pitch' Rz y + yaw' z = E [roll', pitch', yaw'],
  //   E = [cy cp, -sy, 0; sy cp, cy, 0; -sp, 0, 1];  exp(delta) R ~ (I + [delta]x) R, so d(angles) = E^-1
  //   delta.
  Eigen::Matrix3d J;
  J << cy / cp, sy / cp, 0.0,  //
      -sy, cy, 0.0,            //
      cy * sp / cp, sy * sp / cp, 1.0;
  return J;
}

std::optional<ReportedSigmas> propagateToReportedErrors(const Pose& T_est, const Matrix6d& covariance) {
  if (!covariance.allFinite() || (covariance.diagonal().array() < 0.0).any()) return std::nullopt;
  const std::optional<Eigen::Matrix3d> J = eulerZyxJacobian(T_est.linear());
  if (!J) return std::nullopt;
  // Reported = [-(t_true - t_est); -(J delta)] to first order; the signs cancel in A Sigma A^T.
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>().setIdentity();
  A.bottomRightCorner<3, 3>() = *J;
  ReportedSigmas out;
  out.reported_covariance = A * covariance * A.transpose();
  out.euler_covariance = out.reported_covariance.bottomRightCorner<3, 3>();
  out.position_m = covariance.diagonal().head<3>().cwiseSqrt();
  out.euler_rad = out.euler_covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return out;
}

}  // namespace fidpose
