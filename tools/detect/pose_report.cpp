// SPDX-License-Identifier: Apache-2.0
#include "tools/detect/pose_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/rotation_conversions.hpp"

namespace fidpose::tools {

namespace {

constexpr double kRadToDeg = 57.29577951308232;

/// "t (x, y, z) mm  ZYX (yaw, pitch, roll) deg  sigma t s mm r s deg": the 1-sigma values are the square
/// roots of the largest position and rotation variances (the worst axis).
std::string poseText(const Pose& T, const PoseCovariance& cov) {
  const Eigen::Vector3d t_mm = T.translation() * 1e3;
  const EulerZyx e = eulerZyxFromRotation(T.linear());
  const double sigma_t_mm = std::sqrt(std::max(0.0, cov.topLeftCorner<3, 3>().diagonal().maxCoeff())) * 1e3;
  const double sigma_r_deg =
      std::sqrt(std::max(0.0, cov.bottomRightCorner<3, 3>().diagonal().maxCoeff())) * kRadToDeg;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "t (%.1f, %.1f, %.1f) mm  ZYX (%.2f, %.2f, %.2f) deg  sigma <= %.2f mm, %.3f deg", t_mm.x(),
                t_mm.y(), t_mm.z(), e.yaw_z * kRadToDeg, e.pitch_y * kRadToDeg, e.roll_x * kRadToDeg,
                sigma_t_mm, sigma_r_deg);
  return buf;
}

}  // namespace

void writePoseMembers(JsonWriter& w, const Pose& T_a_b, const PoseCovariance& cov) {
  const Eigen::Vector4d q = quaternionWxyzFromRotation(T_a_b.linear());
  w.key("q_wxyz").beginArray();
  for (int i = 0; i < 4; ++i) w.number(q[i], kQuaternionDecimals);
  w.endArray().key("t").beginArray();
  for (int i = 0; i < 3; ++i) w.number(T_a_b.translation()[i], kTranslationDecimals);
  w.endArray().key("cov").beginArray();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) w.numberSignificant(cov(r, c), kCovarianceDigits);
  }
  w.endArray();
}

void writeMarkerPose(JsonWriter& w, const MarkerPoseReport& report) {
  if (report.side_m <= 0.0) return;
  w.key("pose");
  if (!report.has_pose) {
    w.null().key("pose_error").string(report.failure.empty() ? "the pose estimate failed" : report.failure);
    return;
  }
  const RefineResult& best = report.pose.best;
  w.beginObject();
  writePoseMembers(w, best.T_C_T, best.cov);
  w.key("ambiguous").boolean(report.pose.ambiguous);
  w.key("rms_px").number(report.rms_px, kRmsDecimals);
  w.key("side_m").number(report.side_m, kTranslationDecimals);
  w.endObject();
}

void writeTargetPose(JsonWriter& w, const FramePoses& poses) {
  if (!poses.has_map) return;
  w.key("target");
  if (!poses.has_target) {
    w.null()
        .key("target_error")
        .string(poses.target_failure.empty() ? "the target pose estimate failed" : poses.target_failure);
    return;
  }
  const RefineResult& r = poses.target.refined;
  w.beginObject();
  writePoseMembers(w, r.T_C_T, r.cov);
  w.key("inliers").number(poses.target.markers_used).key("matched").number(poses.target.markers_matched);
  w.key("rms_px").number(r.rms_px, kRmsDecimals);
  // The noise model behind cov: the corners' tone curve and the a-posteriori variance factor.
  w.key("tone_gamma").number(poses.tone_gamma, 3);
  w.key("variance_factor").number(poses.target.variance_factor, 4);
  w.endObject();
}

std::string markerPoseLine(const MarkerPoseReport& report) {
  if (report.side_m <= 0.0) return {};
  if (!report.has_pose) return "      pose: none (" + report.failure + ")\n";
  const RefineResult& best = report.pose.best;
  char buf[96];
  std::snprintf(buf, sizeof buf, "  rms %.3f px%s\n", report.rms_px,
                report.pose.ambiguous ? "  AMBIGUOUS" : "");
  return "      pose T_C_M: " + poseText(best.T_C_T, best.cov) + buf;
}

std::string targetPoseLine(const FramePoses& poses) {
  if (!poses.has_map) return {};
  if (!poses.has_target) return "  target: none (" + poses.target_failure + ")\n";
  const RefineResult& r = poses.target.refined;
  char buf[128];
  std::snprintf(buf, sizeof buf, "  %d of %d map markers, rms %.3f px\n", poses.target.markers_used,
                poses.target.markers_matched, r.rms_px);
  return "  target T_C_T: " + poseText(r.T_C_T, r.cov) + buf;
}

}  // namespace fidpose::tools
