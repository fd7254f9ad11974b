// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "geometry/pose.hpp"
#include "geometry/so3.hpp"

namespace fidpose {

/// The error of an estimate of T_a_b in the order and frames of a pose covariance (DESIGN.md):
/// [t_true - t_est (metres, frame a); rotation vector of R_true * R_est^T (radians, frame a)]. Its
/// Mahalanobis norm under the estimate's covariance is the NEES.
inline Eigen::Matrix<double, 6, 1> poseError(const Pose& T_true, const Pose& T_est) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = T_true.translation() - T_est.translation();
  e.tail<3>() = logSO3(T_true.linear() * T_est.linear().transpose());
  return e;
}

}  // namespace fidpose
