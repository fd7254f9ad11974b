// SPDX-License-Identifier: Apache-2.0
#pragma once

// The pipeline's output as `fidpose eval` reads it: the JSON lines of `fidpose detect --map` (one per
// image: its markers and the target's pose T_C_T with covariance).

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry2d.hpp"
#include "geometry/pose.hpp"

namespace fidpose::tools {

/// One detected marker of a pipeline line.
struct LoggedMarker {
  int id = 0;
  std::string dictionary;  ///< OpenCV's name or "DOTS"
  std::array<Point2, 4> corners{};
  bool in_map = false;
};

/// The target pose of one image, as the pipeline reported it.
struct LoggedPose {
  Pose T_C_T = Pose::Identity();
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();  ///< DESIGN.md convention
  int inliers = 0;                                                        ///< markers used
  int matched = 0;                                                        ///< markers of the map detected
  double rms_px = 0.0;
  /// The noise model behind cov, when the pipeline recorded it (NaN when not): the tone curve the corners
  /// were fitted through and the a-posteriori variance factor (1: the fit's chi-square test passed).
  double tone_gamma = std::numeric_limits<double>::quiet_NaN();
  double variance_factor = std::numeric_limits<double>::quiet_NaN();
};

/// One line: an image and what the pipeline found in it.
struct LoggedFrame {
  std::string image;  ///< the image's path as the pipeline gave it
  int line = 0;       ///< line in the log, 1-based
  int width = 0;      ///< the image's size, pixels ("width", "height"); 0 when the line has none
  int height = 0;
  std::vector<LoggedMarker> markers;
  std::optional<LoggedPose> target;  ///< empty when the pipeline had no pose (target null)
  std::string target_error;          ///< the pipeline's reason when there is none
};

/// Reads the JSON lines of `fidpose detect --map ... --json`. Throws ToolError naming the file and line
/// for a line that is not such a record, or a log without any target field (run without --map).
std::vector<LoggedFrame> readDetectLog(const std::string& path);

}  // namespace fidpose::tools
