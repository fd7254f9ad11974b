// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "estimate/pose_refine.hpp"
#include "tools/common/io/json_writer.hpp"
#include "tools/common/pipeline/pose_stage.hpp"

namespace fidpose::tools {

/// Digits written for poses: quaternion components to 1e-9, translations to 1 nm (metres with 9 decimals),
/// covariance entries with 8 significant digits, reprojection RMS to 1e-4 px.
inline constexpr int kQuaternionDecimals = 9;
inline constexpr int kTranslationDecimals = 9;
inline constexpr int kCovarianceDigits = 8;
inline constexpr int kRmsDecimals = 4;

/// Writes the members of a pose object, without the braces: "q_wxyz": [w, x, y, z] (unit, w >= 0),
/// "t": [x, y, z] (metres) of `T_a_b`, and "cov": its 36 covariance entries row-major in DESIGN.md's
/// order [x y z rx ry rz] (position error t_true - t_hat in frame a, m^2; rotation vector of
/// R_true * R_hat^T in frame a, rad^2).
void writePoseMembers(JsonWriter& w, const Pose& T_a_b, const PoseCovariance& cov);

/// The "pose" member of a marker: {"q_wxyz", "t", "cov", "ambiguous", "rms_px", "side_m"} of T_C_M, or
/// null, followed by "pose_error": the reason, when a side was known but the estimate failed; nothing
/// when no side is known for the marker.
void writeMarkerPose(JsonWriter& w, const MarkerPoseReport& report);

/// The "target" member of an image: {"q_wxyz", "t", "cov", "inliers", "matched", "rms_px", "tone_gamma",
/// "variance_factor"} of T_C_T ("inliers": markers used by the final pose; "matched": detections found in
/// the map; the noise model behind cov: the tone curve the corners were fitted through and the
/// a-posteriori variance factor, 1 when the fit's chi-square test passed), or null (and "target_error":
/// the reason) when there is none.
void writeTargetPose(JsonWriter& w, const FramePoses& poses);

/// One indented line for a marker's pose: translation (mm), Z-Y-X angles (degrees), 1-sigma of both,
/// RMS, and "AMBIGUOUS" when the planar pair cannot be told apart. Empty when the marker has no side.
std::string markerPoseLine(const MarkerPoseReport& report);

/// One indented line for the target pose (mm, degrees, 1-sigma, inliers, RMS), or its failure.
std::string targetPoseLine(const FramePoses& poses);

}  // namespace fidpose::tools
