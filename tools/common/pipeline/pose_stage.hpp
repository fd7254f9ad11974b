// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "camera/camera_model.hpp"
#include "estimate/marker_pose.hpp"
#include "estimate/target_pose.hpp"
#include "map/marker_map.hpp"
#include "tools/common/io/camera_file.hpp"

namespace fidpose::tools {

/// What `fidpose detect` estimates beyond the corners, from --camera, --marker-length and --map.
struct PoseSettings {
  std::string camera_path;              ///< calibration file (required for any pose)
  std::optional<double> marker_length;  ///< side of every marker, metres (--marker-length)
  std::string map_path;                 ///< marker map file (--map); empty when none
};

/// The pose of one detected marker, T_C_M.
struct MarkerPoseReport {
  bool has_pose = false;  ///< false: no side known for it, or the estimate failed (see `failure`)
  double side_m = 0.0;    ///< the side used, metres
  bool in_map = false;    ///< the marker is one of the map's
  MarkerPose pose;        ///< best (+ alternative) with covariance, DESIGN.md convention
  /// RMS of all four corners' pixel residuals at the best pose (the refinement's own RMS leaves out
  /// corners its robust loss down-weights, which for a single marker can be all of them).
  double rms_px = 0.0;
  std::string failure;  ///< why there is no pose, when a side was known but the estimate failed
};

/// The poses of one image: one report per detection (same order) and the target's pose T_C_T.
struct FramePoses {
  std::vector<MarkerPoseReport> markers;
  bool has_map = false;        ///< a map was given (the "target" field is written)
  bool has_target = false;     ///< the target pose was estimated
  TargetPose target;           ///< T_C_T with covariance, DESIGN.md convention
  std::string target_failure;  ///< why there is no target pose (has_map && !has_target)
  double tone_gamma = 1.0;     ///< the tone curve the detector was told (the corners' noise model)
};

/// Loads the camera and the map once and estimates per-image poses.
class PoseStage {
 public:
  /// Loads the calibration and the map of `settings`. Throws ToolError with one line naming the file at
  /// fault (unreadable, malformed, parser's line and field).
  explicit PoseStage(const PoseSettings& settings);

  /// The camera for an image of that size (the file's; throws ToolError when the sizes differ).
  [[nodiscard]] CameraModel cameraFor(int width, int height) const {
    return calibration_.cameraFor(width, height);
  }

  /// Per-marker poses (side from --marker-length, else from the map for map markers) and the target pose.
  FramePoses estimate(const CameraModel& camera, const std::vector<MarkerDetection>& detections);

  [[nodiscard]] bool hasMap() const { return has_map_; }
  [[nodiscard]] const MarkerMap& map() const { return map_; }

 private:
  CalibrationFile calibration_;
  std::optional<double> marker_length_;
  bool has_map_ = false;
  MarkerMap map_;
  TargetPoseEstimator estimator_;
  int estimator_capacity_ = 0;
};

}  // namespace fidpose::tools
