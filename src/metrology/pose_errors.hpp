// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

#include "geometry/pose.hpp"

namespace fidpose {

/// A 6-vector [x, y, z, rx, ry, rz] in the order of a pose covariance (DESIGN.md).
using Vector6d = Eigen::Matrix<double, 6, 1>;
/// A 6x6 pose covariance, order [x, y, z, rx, ry, rz] (DESIGN.md).
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The 0.95 quantile of the chi-square distribution with 6 degrees of freedom: a 6-vector error lies
/// inside the 95 % ellipsoid of its covariance when its NEES is at most this.
inline constexpr double kChiSquare6Dof95 = 12.591587243743977;

/// The two-sided 95 % quantile of the standard normal distribution: |e_i| <= kNormal95 * sigma_i.
inline constexpr double kNormal95 = 1.959963984540054;

/// An angle wrapped to (-pi, pi], radians.
double wrapAngle(double angle_rad);

/// The Z-Y-X angles of a rotation as a vector [roll_x, pitch_y, yaw_z] (radians; eulerZyxFromRotation),
/// the order in which metrology reports angles (ISO 9283's a, b, c).
Eigen::Vector3d eulerZyxVector(const Eigen::Matrix3d& R);

/// The errors of one estimate of a pose T_a_b (T_C_T in `fidpose eval`) against its ground truth.
struct PoseErrors {
  /// t_est - t_true, metres, frame a, per axis [x, y, z].
  Eigen::Vector3d position_error_m = Eigen::Vector3d::Zero();
  /// |t_est - t_true|, metres.
  double position_error_norm_m = 0.0;
  /// Z-Y-X angles of the estimate minus those of the truth, each wrapped to (-pi, pi]:
  /// [roll_x (alpha), pitch_y (beta), yaw_z (gamma)], radians (as the Stewart-platform paper and ISO 9283
  /// compare angles).
  Eigen::Vector3d euler_error_rad = Eigen::Vector3d::Zero();
  /// |log(R_est R_true^T)|, the angle of the rotation between estimate and truth, radians in [0, pi].
  double rotation_angle_rad = 0.0;
  /// The error in the covariance convention of DESIGN.md: [t_true - t_est; rotvec(R_true R_est^T)]
  /// (metres, radians, frame a). Note the sign: opposite to position_error_m.
  Vector6d error = Vector6d::Zero();
};

/// The errors of `T_est` against `T_true` (both T_a_b). Near pitch +/-pi/2 the Z-Y-X angle differences
/// are ill-conditioned (roll and yaw trade off); rotation_angle_rad and error stay well defined.
PoseErrors comparePoses(const Pose& T_true, const Pose& T_est);

/// How a 6-vector error (DESIGN.md convention) sits in its covariance.
struct CovarianceCheck {
  /// e^T cov^-1 e; empty when the covariance is not finite, not symmetric positive definite, or so badly
  /// conditioned (smallest eigenvalue below 1e-12 of the largest) that its inverse means nothing.
  std::optional<double> nees;
  /// nees <= kChiSquare6Dof95; empty with nees.
  std::optional<bool> inside_95_ellipsoid;
  /// Per axis |e_i| <= kNormal95 * sqrt(cov_ii); an axis whose variance is not finite and positive is empty.
  std::array<std::optional<bool>, 6> inside_95_interval{};
};

/// The NEES and the 95 % ellipsoid and per-axis interval hits of `error` under `covariance`, both in the
/// convention of DESIGN.md (e.g. PoseErrors::error and the estimate's covariance).
CovarianceCheck checkCovariance(const Vector6d& error, const Matrix6d& covariance);

/// d[roll_x, pitch_y, yaw_z] / d(delta) for R' = exp(delta) R at delta = 0 (delta a rotation vector in the
/// parent frame, the perturbation of DESIGN.md's convention). Analytic: the inverse of the map from Z-Y-X
/// angle rates to angular velocity in the parent frame,
///     [ cos(yaw)/cos(pitch),           sin(yaw)/cos(pitch),           0 ]
///     [ -sin(yaw),                     cos(yaw),                      0 ]
///     [ cos(yaw) tan(pitch),           sin(yaw) tan(pitch),           1 ]
/// Empty at gimbal lock (|cos(pitch)| < 1e-9), where the angles are not differentiable.
std::optional<Eigen::Matrix3d> eulerZyxJacobian(const Eigen::Matrix3d& R);

/// The per-axis standard deviations of the reported errors of PoseErrors.
struct ReportedSigmas {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();        ///< of position_error_m, metres, frame a
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();         ///< of euler_error_rad [roll, pitch, yaw]
  Eigen::Matrix3d euler_covariance = Eigen::Matrix3d::Zero();  ///< 3x3 covariance of euler_error_rad
  /// 6x6 covariance of [position_error_m; euler_error_rad], cross terms included.
  Matrix6d reported_covariance = Matrix6d::Zero();
};

/// Propagates the estimate's 6x6 covariance (DESIGN.md convention) to the reported errors: the position
/// error's covariance is the covariance's position block (the sign flip t_est - t_true does not change
/// it); the Euler angle errors' is J Sigma_rot J^T with J = eulerZyxJacobian(R_est) (to first order,
/// R_true = exp(delta) R_est with delta ~ N(0, Sigma_rot)). Empty when the covariance is not finite, has
/// a negative variance, or R_est is at gimbal lock.
std::optional<ReportedSigmas> propagateToReportedErrors(const Pose& T_est, const Matrix6d& covariance);

}  // namespace fidpose
