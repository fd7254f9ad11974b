// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.hpp"

namespace fidpose {

/// One 3D point that a pose used (a corner of an inlier marker), everything in the camera frame C.
struct InfluencePoint {
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();   ///< the point, metres, frame C
  Eigen::Vector3d n_C = Eigen::Vector3d::UnitZ();  ///< normal of its marker plane (need not be unit), frame C
  /// Velocity of the point due to the target's rotation: the tangential velocity about the rotation
  /// centre (tangentialVelocity), frame C, any unit; zero when the motion has no rotation.
  Eigen::Vector3d v_rotation_C = Eigen::Vector3d::Zero();
  /// The point's local velocity due to the translational motion (e.g. along the slide), frame C, any
  /// unit; zero when the motion has no translation.
  Eigen::Vector3d v_translation_C = Eigen::Vector3d::Zero();
};

/// The influencing parameters of one frame (the spacecraft marker-mapping paper, section 7), over the
/// points the pose used, frame C. Angles between lines are acute, [0, pi/2] radians.
struct InfluencingParams {
  /// beta: mean over the points of the angle between the optical axis z_C and the point's marker normal.
  double beta_rad = 0.0;
  /// alpha: mean angle between the projection line (camera centre to the point) and the marker normal.
  double alpha_rad = 0.0;
  /// alpha2: mean angle between the rotational (tangential) velocity and the projection line, over the
  /// points whose rotational velocity is not zero; empty when none moves.
  std::optional<double> alpha2_rad;
  /// alpha3: the same with the local translational velocity; empty when none moves.
  std::optional<double> alpha3_rad;
  /// LongZ: max z_C - min z_C over the points (the largest longitudinal distance between two), metres.
  double long_z_m = 0.0;
  /// TransvX: max x_C - min x_C over the points (the largest transverse distance between two), metres.
  double transv_x_m = 0.0;
  /// DistBar: mean distance of the points from their barycentre, metres.
  double dist_bar_m = 0.0;
  /// Npoints: the number of points.
  int n_points = 0;
  /// Dist_BC: distance from the camera centre (origin of C) to the barycentre, metres.
  double dist_bc_m = 0.0;
};

/// The influencing parameters of the points a pose used. Each point carries its marker's normal, so a
/// marker weighs by its number of inlier corners, as the paper's per-point means do. The paper's
/// "longitudinal" and "transverse" distances are read as extents along the camera's z and x axes. A
/// velocity is taken as zero when its norm is at most 1e-12 of the largest of its kind in the frame.
/// Empty when there is no point, a value is not finite, a normal is zero or a point is at the camera
/// centre (its projection line undefined).
std::optional<InfluencingParams> influencingParameters(const std::vector<InfluencePoint>& points);

/// The tangential velocity omega x (p - c) of a point `p_C` of a body rotating with angular velocity
/// `omega_C` (rad/s, frame C) about a centre `centre_C` (metres, frame C): metres/second, frame C.
Eigen::Vector3d tangentialVelocity(const Eigen::Vector3d& omega_C, const Eigen::Vector3d& centre_C,
                                   const Eigen::Vector3d& p_C);

/// Appends the four corners of a square marker of side `side_m` with pose `T_C_M` (DESIGN.md's marker
/// frame: corners (-+L/2, +-L/2, 0), normal +z_M), each with the marker's normal in C and zero velocities.
void appendMarkerCorners(const Pose& T_C_M, double side_m, std::vector<InfluencePoint>* points);

}  // namespace fidpose
