// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace fidpose {

/// The skew-symmetric matrix [v]x with [v]x * u = v x u.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// The rotation matrix of a rotation vector (axis times angle, radians): Rodrigues' formula, with a
/// Taylor expansion below 1e-4 rad so that tiny vectors keep full precision.
///
///     Eigen::Matrix3d R = expSO3({0.0, 0.0, M_PI / 2});  // 90 degrees about z
Eigen::Matrix3d expSO3(const Eigen::Vector3d& rotation_vector);

/// The rotation vector (radians, angle in [0, pi]) of a rotation matrix, the inverse of expSO3.
/// Computed through the unit quaternion (angle = 2 atan2(|v|, w)), which stays accurate near 0 and near
/// pi where the trace formula loses digits. `R` must be a rotation (orthonormal, det +1) to ~1e-9; it is
/// not re-orthonormalised. At exactly pi the sign of the axis is arbitrary.
Eigen::Vector3d logSO3(const Eigen::Matrix3d& R);

/// The left Jacobian of SO(3) at `rotation_vector` phi: exp(phi + d) ~= exp(Jl(phi) d) exp(phi) for small d.
///     Jl = I + (1 - cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2,   t = |phi|
Eigen::Matrix3d leftJacobianSO3(const Eigen::Vector3d& rotation_vector);

/// The right Jacobian of SO(3): exp(phi + d) ~= exp(phi) exp(Jr(phi) d); Jr(phi) = Jl(-phi).
Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& rotation_vector);

/// The inverse of the left Jacobian (closed form):
///     Jl^-1 = I - 1/2 [phi]x + (1/t^2 - (1 + cos t)/(2 t sin t)) [phi]x^2
/// Finite for |phi| < 2 pi; used to map a small rotation error to a change of rotation vector.
Eigen::Matrix3d leftJacobianInverseSO3(const Eigen::Vector3d& rotation_vector);

/// The inverse of the right Jacobian: Jr^-1(phi) = Jl^-1(-phi).
Eigen::Matrix3d rightJacobianInverseSO3(const Eigen::Vector3d& rotation_vector);

/// The angle (radians, [0, pi]) of the rotation R_a * R_b^T, the geodesic distance between two rotations.
double rotationAngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace fidpose
