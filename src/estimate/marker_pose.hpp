// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "camera/camera_model.hpp"
#include "core/status.hpp"
#include "detect/detection.hpp"
#include "estimate/pose_refine.hpp"

namespace fidpose {

/// The pose of one square marker from its four corners, with the planar ambiguity made explicit.
///
/// A square seen nearly face-on fits two poses almost equally well: the marker tilted one way or the
/// mirror way about the line of sight. Both are computed (a homography decomposition and its mirror, each
/// refined by refinePose on the corners' joint covariance) and compared by their chi-square. The pose is
/// `ambiguous` when the worse one is within `kAmbiguityChi2` of the better (the data cannot tell them
/// apart at 99.9 %), when the alternative lies inside the best one's 99.9 % confidence ellipsoid, or when
/// both starts reach the same minimum with the tilt poorly determined (the fold where the two branches
/// merge, nearly frontal views of small markers, where the errors' tails are far heavier than the
/// covariance's). A
/// confident answer (ambiguous false) is then never the wrong one of the pair except with probability below
/// 0.1 % under the reported corner noise.
struct MarkerPose {
  RefineResult best;         ///< T_C_M: the marker's pose in the camera frame, with covariance
  RefineResult alternative;  ///< the other solution of the pair
  bool has_alternative = false;
  bool ambiguous = false;
  /// chi2(alternative) - chi2(best), the log-likelihood ratio (times 2) between the two.
  double chi2_gap = 0.0;
};

/// Chi-square gap under which the two planar solutions are called ambiguous: the 99.9 % quantile of a
/// chi-square with one degree of freedom (10.83), the likelihood-ratio test between two hypotheses.
inline constexpr double kAmbiguityChi2 = 10.83;
/// The pose is also ambiguous when the alternative lies within the best pose's 99.9 % confidence
/// ellipsoid (chi-square with 6 degrees of freedom).
inline constexpr double kReachChi2 = 22.46;
/// Two refinements whose poses are closer than this (squared Mahalanobis distance under the best pose's
/// covariance: a thousandth of a sigma) reached the same minimum: a single solution, at the fold where the
/// two branches merge.
inline constexpr double kSameMinimumChi2 = 1e-6;
/// Such a pose is ambiguous when its 99.9 % region reaches farther than this in rotation (radians, 5
/// degrees): the fold then leaves the cost far from quadratic in the tilt (on 3000 single markers like the
/// benchmark's, every merged pose outside its 99.9 % ellipsoid had a rotation sigma above 1.5 degrees).
inline constexpr double kFoldReachRad = 0.0872664626;

/// The pose T_C_M of a marker of side `side_m` (metres, marker frame per DESIGN.md) from its detection.
/// Uses the joint corner covariance of the detection. Allocation-free.
Status estimateMarkerPose(const CameraModel& camera, const MarkerDetection& detection, double side_m,
                          MarkerPose* pose);

/// The marker frame's corners TL, TR, BR, BL for side `side_m`: (-L/2, L/2, 0), (L/2, L/2, 0),
/// (L/2, -L/2, 0), (-L/2, -L/2, 0).
void markerCorners(double side_m, Eigen::Vector3d corners[4]);

/// Planar pose from a homography: the pose T_C_P of a plane (points (x, y, 0)) from >= 4 points of it and
/// their normalised image coordinates (X/Z, Y/Z), and the mirror solution about the line of sight to the
/// points' centroid. False for a degenerate configuration.
bool planarPoseCandidates(const Eigen::Vector2d* plane_xy, const Eigen::Vector2d* normalized, int count,
                          Pose* first, Pose* mirror);

}  // namespace fidpose
