// SPDX-License-Identifier: Apache-2.0
#include "tools/common/pipeline/host_detector.hpp"

#include <algorithm>
#include <span>
#include <string>

#include "platform/clock/monotonic_clock.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/image_io.hpp"

namespace fidpose::tools {

namespace {

std::string describe(const Status& status) {
  std::string text = statusMessage(status.code);
  if (status.detail != nullptr) text += std::string(": ") + status.detail;
  return text;
}

bool sameCamera(const CameraModel& a, const CameraModel& b) {
  if (a.lens() != b.lens() || a.width() != b.width() || a.height() != b.height() || a.fx() != b.fx() ||
      a.fy() != b.fy() || a.cx() != b.cx() || a.cy() != b.cy() ||
      a.coefficientCount() != b.coefficientCount()) {
    return false;
  }
  const std::span<const double> ka = a.coefficients(), kb = b.coefficients();
  return std::equal(ka.begin(), ka.end(), kb.begin(), kb.end());
}

}  // namespace

void HostDetector::ensureFits(int width, int height) {
  if (initialised_ && width <= limits_.max_width && height <= limits_.max_height) return;
  const DetectorLimits defaults{};
  DetectorLimits limits = defaults;
  limits.max_width = std::max({defaults.max_width, width, initialised_ ? limits_.max_width : 0});
  limits.max_height = std::max({defaults.max_height, height, initialised_ ? limits_.max_height : 0});
  // Capacities scale with the area so that a larger image does not run out of candidate slots sooner.
  const double area_ratio = static_cast<double>(limits.max_width) * limits.max_height /
                            (static_cast<double>(defaults.max_width) * defaults.max_height);
  const double scale = std::max(1.0, area_ratio);
  limits.max_candidates = static_cast<int>(defaults.max_candidates * scale);
  limits.max_markers = static_cast<int>(defaults.max_markers * scale);
  const Status status = detector_.init(limits, params_, &platform::monotonicNs);
  if (!status.ok()) throw ToolError("cannot create the detector: " + describe(status));
  limits_ = limits;
  initialised_ = true;
  camera_applied_ = false;  // init() forgets the camera
  ++creations_;
}

void HostDetector::setCamera(const CameraModel& camera) {
  if (camera_ && sameCamera(*camera_, camera)) return;
  camera_ = camera;
  camera_applied_ = false;
}

DetectionRun HostDetector::detect(const cv::Mat& grey) {
  if (grey.empty() || grey.type() != CV_8UC1)
    throw ToolError("detector input must be a non-empty 8-bit grey image");
  ensureFits(grey.cols, grey.rows);
  if (camera_ && !camera_applied_) {
    const Status status = detector_.setCamera(*camera_);
    if (!status.ok()) throw ToolError("cannot give the camera to the detector: " + describe(status));
    camera_applied_ = true;
  }
  const ImageView view = viewOf(grey);
  const std::int64_t t0 = platform::monotonicNs();
  const Status status = detector_.detect(view);
  const std::int64_t t1 = platform::monotonicNs();
  if (!status.ok()) throw ToolError("detection failed: " + describe(status));
  DetectionRun run;
  run.time_ms = static_cast<double>(t1 - t0) * 1e-6;
  run.markers.assign(detector_.markers().begin(), detector_.markers().end());
  return run;
}

MapMarkerKinds mapMarkerKinds(const MarkerMap& map) {
  MapMarkerKinds kinds;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const MapMarker& m = map.marker(i);
    if (m.kind == MarkerKind::kDots) {
      kinds.dots = true;
    } else if (std::find(kinds.dictionaries.begin(), kinds.dictionaries.end(), m.dictionary) ==
               kinds.dictionaries.end()) {
      kinds.dictionaries.push_back(m.dictionary);
    }
  }
  return kinds;
}

}  // namespace fidpose::tools
