// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dict/dictionary.hpp"
#include "tools/common/pipeline/truth_match.hpp"

namespace fidpose::tools {

/// What one detector found in one frame, in OpenCV's corner order and pixel convention, and how long
/// the detection call took.
struct TimedDetections {
  std::vector<LabelledQuad> markers;
  double time_ms = 0.0;  ///< wall time of the detector's detection call alone (monotonic clock)
};

/// One detector under benchmark, configured for DICT_APRILTAG_36h11 markers and run single-threaded.
class BenchDetector {
 public:
  virtual ~BenchDetector() = default;
  /// Short name for the table, e.g. "opencv-subpix".
  [[nodiscard]] virtual std::string name() const = 0;
  /// Detects in an 8-bit grey image.
  virtual TimedDetections detect(const cv::Mat& grey) = 0;
};

/// fidpose's detector (DICT_APRILTAG_36h11 at its default correction).
std::unique_ptr<BenchDetector> makeFidposeBenchDetector();

/// How OpenCV's aruco detector refines corners (cv::aruco::CornerRefineMethod).
enum class ArucoRefinement { kNone, kSubpix, kAprilTag };
/// OpenCV 4.6's cv::aruco::detectMarkers with default DetectorParameters except the refinement, for the
/// markers of `dictionary` (OpenCV's enum value is the DictionaryId's).
std::unique_ptr<BenchDetector> makeOpenCvBenchDetector(
    ArucoRefinement refinement, DictionaryId dictionary = DictionaryId::DICT_APRILTAG_36h11);

/// AprilTag 3 (libapriltag) with tag36h11, nthreads 1, refine_edges 1 and the given quad_decimate.
/// Corners are converted to OpenCV's order and pixel convention (see apriltag_runner.cpp).
std::unique_ptr<BenchDetector> makeAprilTagBenchDetector(float quad_decimate);

}  // namespace fidpose::tools
