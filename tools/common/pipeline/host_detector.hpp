// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "camera/camera_model.hpp"
#include "detect/detector.hpp"
#include "map/marker_map.hpp"

namespace fidpose::tools {

/// The markers found in one image and the detection's wall time.
struct DetectionRun {
  std::vector<MarkerDetection> markers;
  double time_ms = 0.0;  ///< monotonic wall time of Detector::detect() alone (grey image already in memory)
};

/// The core Detector as the host tools use it. The detector is created on first use with limits that
/// fit that image (never smaller than DetectorLimits' defaults) and created anew, outside the timed
/// region, only when a later image is larger than the current limits; so a run over same-size frames
/// creates it once. Candidate and marker capacities grow with the image area.
class HostDetector {
 public:
  explicit HostDetector(const DetectorParams& params) : params_(params) {}

  /// Detects markers in an 8-bit single-channel image. Throws ToolError when the core rejects the
  /// parameters or the image.
  DetectionRun detect(const cv::Mat& grey);

  /// The calibrated camera of the next images (Detector::setCamera: corners refined with the lens
  /// distortion taken out). Handed to the detector before the next detect(), outside the timed part, and
  /// again whenever the detector is created anew; setting the same camera again costs nothing. Throws
  /// ToolError when the core refuses it.
  void setCamera(const CameraModel& camera);

  /// The detector's counters and stage timings of the last image.
  [[nodiscard]] const DetectorStats& stats() const { return detector_.stats(); }
  [[nodiscard]] const DetectorTimings& timings() const { return detector_.timings(); }
  /// How many times the detector was created (1 for same-size inputs).
  [[nodiscard]] int creations() const { return creations_; }

 private:
  void ensureFits(int width, int height);

  DetectorParams params_;
  Detector detector_;
  DetectorLimits limits_{};
  bool initialised_ = false;
  int creations_ = 0;
  std::optional<CameraModel> camera_;
  bool camera_applied_ = false;  ///< camera_ has been given to the current detector
};

/// The marker kinds a map's markers use: its dictionaries, in the order they first appear, and whether
/// it holds dot markers. What a detector must search to find the map's markers.
struct MapMarkerKinds {
  std::vector<DictionaryId> dictionaries;
  bool dots = false;
};
MapMarkerKinds mapMarkerKinds(const MarkerMap& map);

}  // namespace fidpose::tools
