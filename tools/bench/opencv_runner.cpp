// SPDX-License-Identifier: Apache-2.0
// OpenCV 4.6's aruco module (opencv_contrib) as a benchmark baseline.
#include <opencv2/aruco.hpp>

#include "platform/clock/monotonic_clock.hpp"
#include "tools/bench/bench_detector.hpp"

namespace fidpose::tools {

namespace {

class OpenCvRunner final : public BenchDetector {
 public:
  OpenCvRunner(ArucoRefinement refinement, DictionaryId dictionary)
      : refinement_(refinement),
        dictionary_(cv::aruco::getPredefinedDictionary(static_cast<int>(dictionary))),
        params_(cv::aruco::DetectorParameters::create()) {
    switch (refinement) {
      case ArucoRefinement::kNone: params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE; break;
      case ArucoRefinement::kSubpix: params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX; break;
      case ArucoRefinement::kAprilTag:
        params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_APRILTAG;
        break;
    }
  }

  [[nodiscard]] std::string name() const override {
    switch (refinement_) {
      case ArucoRefinement::kNone: return "opencv-default";
      case ArucoRefinement::kSubpix: return "opencv-subpix";
      case ArucoRefinement::kAprilTag: return "opencv-apriltag";
    }
    return "opencv";
  }

  TimedDetections detect(const cv::Mat& grey) override {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    const std::int64_t t0 = platform::monotonicNs();
    cv::aruco::detectMarkers(grey, dictionary_, corners, ids, params_);
    const std::int64_t t1 = platform::monotonicNs();
    TimedDetections out;
    out.time_ms = static_cast<double>(t1 - t0) * 1e-6;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      LabelledQuad quad;
      quad.id = ids[i];
      for (std::size_t k = 0; k < 4; ++k) quad.corners[k] = {corners[i][k].x, corners[i][k].y};
      out.markers.push_back(quad);
    }
    return out;
  }

 private:
  ArucoRefinement refinement_;
  cv::Ptr<cv::aruco::Dictionary> dictionary_;
  cv::Ptr<cv::aruco::DetectorParameters> params_;
};

}  // namespace

std::unique_ptr<BenchDetector> makeOpenCvBenchDetector(ArucoRefinement refinement, DictionaryId dictionary) {
  return std::make_unique<OpenCvRunner>(refinement, dictionary);
}

}  // namespace fidpose::tools
