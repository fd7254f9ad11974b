// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

#include <Eigen/Core>

#include "core/status.hpp"

namespace fidpose {

/// One pose that maps the three target points onto the three bearings: x_C ~ R_C_T * X_T + t_C_T.
struct P3PSolution {
  Eigen::Matrix3d R_C_T = Eigen::Matrix3d::Identity();  ///< rotation target -> camera
  Eigen::Vector3d t_C_T = Eigen::Vector3d::Zero();      ///< target origin in the camera frame, metres
  Eigen::Vector3d depths =
      Eigen::Vector3d::Zero();  ///< lambda_i: distance of point i from the camera, metres
  /// Largest distance between a given bearing and the unit vector to R X_i + t (~ the angle, radians). An
  /// exact solver gives ~1e-15 on noiseless and noisy data alike; larger values flag numerical trouble.
  double residual = 0.0;
};

/// Up to four real solutions of one P3P problem, fixed storage.
struct P3PSolutions {
  static constexpr int kMaxSolutions = 4;
  std::array<P3PSolution, kMaxSolutions> solutions;
  int count = 0;  ///< number of valid entries in `solutions`
};

/// Solves the perspective-three-point problem in closed form with Lambda Twist (M. Persson, K. Nordberg,
/// "Lambda Twist: An Accurate Fast Robust Perspective Three Point (P3P) Solver", ECCV 2018, Algorithm 1):
/// the squared-distance constraints on the depths lambda_i (a_ij, b_ij of the paper's eq. (3)) give two
/// homogeneous conics D1, D2 in (lambda_1, lambda_2, lambda_3); a real root gamma of det(D1 + gamma D2) = 0
/// makes D0 = D1 + gamma D2 a degenerate conic, whose eigendecomposition with a known zero eigenvalue
/// (Algorithm 2) splits it into two planes through the origin. Each plane meets the conics in at most two
/// rays; the depths along a ray follow from one distance constraint, are polished by Gauss-Newton on all
/// three constraints, and the pose follows from the two congruent triangles. Where this file departs from
/// the paper's parametrisation (a plane basis from the eigenvectors instead of dividing by one component,
/// the cubic taken in gamma or 1/gamma, whichever has the larger leading coefficient), it says so.
///
/// `bearings_C`: three unit vectors in the camera frame (|y| = 1 within 1e-6), the directions of the
/// points; `points_T`: the three points in the target frame, metres. Every solution has all three
/// depths > 0 (points in front along their bearings); solutions are distinct.
///
/// Returns kInvalidArgument for non-finite input or non-unit bearings, kDegenerate for (nearly) collinear
/// or coincident points, coincident bearings, and kNotFound when no real solution puts all points in front
/// of the camera; `out->count` is then 0. Allocation-free, no exceptions.
///
///     P3PSolutions sols;
///     if (solveP3P(y, X, &sols).ok())
///       for (int i = 0; i < sols.count; ++i) use(sols.solutions[i].R_C_T, sols.solutions[i].t_C_T);
Status solveP3P(const std::array<Eigen::Vector3d, 3>& bearings_C,
                const std::array<Eigen::Vector3d, 3>& points_T, P3PSolutions* out);

}  // namespace fidpose
