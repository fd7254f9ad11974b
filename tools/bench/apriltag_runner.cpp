// SPDX-License-Identifier: Apache-2.0
// AprilTag 3 (Debian's libapriltag) as a benchmark baseline.
//
// Corner order. OpenCV's DICT_APRILTAG_36h11 markers are the official AprilTag images rotated by 180
// degrees (tests/data/README.md), and the two libraries also go round the quad in opposite
// directions: OpenCV's corners run clockwise on screen (TL, TR, BR, BL as printed), AprilTag's p[k] are
// H * (-1, 1), (1, 1), (1, -1), (-1, -1) and run counter-clockwise on screen. Together: AprilTag corner k
// is OpenCV corner (1 - k) mod 4 (0<->1, 2<->3); the plain rotation (k + 2) % 4 alone does not hold.
// Evidence, measured with the core renderer (1280x960, 12 markers of 60..200 px, 5 frames, 60 tags,
// quad_decimate 1): corner RMS against truth 0.065 px with (1 - k) mod 4 and 104..150 px with each of the
// other seven rotations and reflections, (k + 2) % 4 included.
//
// Pixel convention. AprilTag puts the centre of pixel (x, y) at (x + 0.5, y + 0.5) (its bilinear sampling
// and its decimation rescaling both treat pixel centres as half-integers); OpenCV and fidpose put it at
// (x, y). Evidence from the same frames: the mean of AprilTag's tag centres minus the true centres is
// (+0.497, +0.498) px, so kAprilTagToOpenCvPx = -0.5. The bench prints the mean signed corner error of
// every detector under its table; for the AprilTag rows it is about 0 after this shift.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cstdio>

#include "platform/clock/monotonic_clock.hpp"
#include "tools/bench/bench_detector.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

namespace {

/// Added to AprilTag's corner coordinates to get OpenCV's pixel convention.
constexpr double kAprilTagToOpenCvPx = -0.5;

class AprilTagRunner final : public BenchDetector {
 public:
  explicit AprilTagRunner(float quad_decimate) : decimate_(quad_decimate) {
    family_ = tag36h11_create();
    detector_ = apriltag_detector_create();
    if (family_ == nullptr || detector_ == nullptr) throw ToolError("cannot create the AprilTag detector");
    apriltag_detector_add_family(detector_, family_);
    detector_->nthreads = 1;
    detector_->quad_decimate = quad_decimate;
    detector_->refine_edges = true;
  }
  ~AprilTagRunner() override {
    if (detector_ != nullptr) apriltag_detector_destroy(detector_);
    if (family_ != nullptr) tag36h11_destroy(family_);
  }
  AprilTagRunner(const AprilTagRunner&) = delete;
  AprilTagRunner& operator=(const AprilTagRunner&) = delete;

  [[nodiscard]] std::string name() const override {
    char buf[32];
    std::snprintf(buf, sizeof buf, "apriltag3-dec%g", static_cast<double>(decimate_));
    return buf;
  }

  TimedDetections detect(const cv::Mat& grey) override {
    // AprilTag's image view over OpenCV's buffer; it does not write to it.
    image_u8_t image{grey.cols, grey.rows, static_cast<std::int32_t>(grey.step[0]),
                     const_cast<std::uint8_t*>(grey.ptr<std::uint8_t>(0))};
    const std::int64_t t0 = platform::monotonicNs();
    zarray_t* detections = apriltag_detector_detect(detector_, &image);
    const std::int64_t t1 = platform::monotonicNs();
    TimedDetections out;
    out.time_ms = static_cast<double>(t1 - t0) * 1e-6;
    for (int i = 0; i < zarray_size(detections); ++i) {
      apriltag_detection_t* det = nullptr;
      zarray_get(detections, i, &det);
      LabelledQuad quad;
      quad.id = det->id;
      for (int k = 0; k < 4; ++k) {
        quad.corners[static_cast<std::size_t>((5 - k) % 4)] = {det->p[k][0] + kAprilTagToOpenCvPx,
                                                               det->p[k][1] + kAprilTagToOpenCvPx};
      }
      out.markers.push_back(quad);
    }
    apriltag_detections_destroy(detections);
    return out;
  }

 private:
  float decimate_;
  apriltag_family_t* family_ = nullptr;
  apriltag_detector_t* detector_ = nullptr;
};

}  // namespace

std::unique_ptr<BenchDetector> makeAprilTagBenchDetector(float quad_decimate) {
  return std::make_unique<AprilTagRunner>(quad_decimate);
}

}  // namespace fidpose::tools
