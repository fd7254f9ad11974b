// SPDX-License-Identifier: Apache-2.0
#include "tools/common/pipeline/pose_stage.hpp"

#include <algorithm>
#include <limits>

#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/map_file.hpp"

namespace fidpose::tools {

namespace {

std::string describe(const Status& status) {
  std::string text = statusMessage(status.code);
  if (status.detail != nullptr) text += std::string(": ") + status.detail;
  return text;
}

/// RMS pixel residual of the four corners of `d` at the marker pose T_C_M.
double cornerRmsPx(const CameraModel& camera, const MarkerDetection& d, double side_m, const Pose& T_C_M) {
  ObservationBlock block;
  block.count = 4;
  Eigen::Vector3d corners_M[4];
  markerCorners(side_m, corners_M);
  for (int c = 0; c < 4; ++c) {
    block.p_T[c] = corners_M[c];
    block.px[c] = {d.corners[c].x, d.corners[c].y};
  }
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 8; ++c) block.cov_px2(r, c) = d.corners_cov_px2[r][c];
  }
  double chi2 = 0.0, rms = 0.0;
  return evaluatePose(camera, &block, 1, T_C_M, &chi2, &rms) ? rms : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

PoseStage::PoseStage(const PoseSettings& settings)
    : calibration_(CalibrationFile::load(settings.camera_path)), marker_length_(settings.marker_length) {
  if (!settings.map_path.empty()) {
    loadMarkerMapFile(settings.map_path, &map_);
    has_map_ = true;
  }
}

FramePoses PoseStage::estimate(const CameraModel& camera, const std::vector<MarkerDetection>& detections) {
  FramePoses out;
  out.markers.resize(detections.size());
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const MarkerDetection& d = detections[i];
    MarkerPoseReport& r = out.markers[i];
    const int m = has_map_ ? map_.find(d.kind, d.dictionary, d.id) : -1;
    r.in_map = m >= 0;
    if (marker_length_) {
      r.side_m = *marker_length_;
    } else if (r.in_map) {
      r.side_m = map_.marker(static_cast<std::size_t>(m)).side_m;
    } else {
      continue;  // no side known for it: corners only
    }
    // A dot marker's vertex order is arbitrary, so its own pose is only defined up to a quarter turn
    // about its normal; it is still the pose of a square of that side.
    const Status s = estimateMarkerPose(camera, d, r.side_m, &r.pose);
    r.has_pose = s.ok();
    if (s.ok()) {
      r.rms_px = cornerRmsPx(camera, d, r.side_m, r.pose.best.T_C_T);
    } else {
      r.failure = describe(s);
    }
  }

  out.has_map = has_map_;
  if (!has_map_) return out;
  const int count = static_cast<int>(detections.size());
  if (estimator_capacity_ == 0 || count > estimator_capacity_) {
    // Sized for the largest frame so far; a re-init happens only when a frame has more markers.
    const int capacity = std::max({count, 64, estimator_capacity_});
    const Status s = estimator_.init(capacity);
    if (!s.ok()) throw ToolError("cannot create the target pose estimator: " + describe(s));
    estimator_capacity_ = capacity;
  }
  const Status s = estimator_.estimate(camera, map_, detections.data(), count, &out.target);
  out.has_target = s.ok();
  if (!s.ok()) out.target_failure = describe(s);
  return out;
}

}  // namespace fidpose::tools
