// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>

namespace fidpose {

/// A rigid transform T_a_b: maps a point from frame b to frame a, p_a = T_a_b * p_b (DESIGN.md).
/// Name variables after their frames: `Pose T_C_T` is the target's pose in the camera frame.
///
///     Pose T_C_T = makePose(R_C_T, t_C_T);
///     Eigen::Vector3d p_C = T_C_T * p_T;
///     Pose T_T_C = T_C_T.inverse(Eigen::Isometry);
using Pose = Eigen::Isometry3d;

/// The transform with rotation `R_a_b` and translation `t_a_b` (the origin of b in frame a).
inline Pose makePose(const Eigen::Matrix3d& R_a_b, const Eigen::Vector3d& t_a_b) {
  Pose T = Pose::Identity();
  T.linear() = R_a_b;
  T.translation() = t_a_b;
  return T;
}

/// The inverse of a rigid transform (T_b_a from T_a_b), using R^T rather than a general matrix inverse.
inline Pose inversePose(const Pose& T_a_b) { return T_a_b.inverse(Eigen::Isometry); }

}  // namespace fidpose
