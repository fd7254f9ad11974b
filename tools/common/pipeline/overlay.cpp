// SPDX-License-Identifier: Apache-2.0
#include "tools/common/pipeline/overlay.hpp"

#include <algorithm>
#include <string>

#include <opencv2/imgproc.hpp>

namespace fidpose::tools {

namespace {

// Subpixel drawing: OpenCV's shift argument with 4 fractional bits.
constexpr int kShift = 4;
constexpr double kScale = 1 << kShift;

cv::Point fixedPoint(double x, double y) { return {cvRound(x * kScale), cvRound(y * kScale)}; }

int lineWidth(const cv::Mat& image) { return std::max(1, std::max(image.cols, image.rows) / 800); }

}  // namespace

void drawMarkers(cv::Mat& bgr, const std::vector<MarkerDetection>& markers) {
  const int width = lineWidth(bgr);
  const cv::Scalar green(0, 200, 0), red(0, 0, 255), blue(255, 60, 0), white(255, 255, 255);
  for (const MarkerDetection& m : markers) {
    for (int k = 0; k < 4; ++k) {
      const Point2 a = m.corners[k];
      const Point2 b = m.corners[(k + 1) % 4];
      cv::line(bgr, fixedPoint(a.x, a.y), fixedPoint(b.x, b.y), green, width, cv::LINE_AA, kShift);
    }
    const double half = 2.0 + width;
    const Point2 c0 = m.corners[0];
    cv::rectangle(bgr, fixedPoint(c0.x - half, c0.y - half), fixedPoint(c0.x + half, c0.y + half), red, width,
                  cv::LINE_AA, kShift);
    double cx = 0.0, cy = 0.0;
    for (const Point2& p : m.corners) {
      cx += p.x / 4.0;
      cy += p.y / 4.0;
    }
    std::string label = m.kind == MarkerKind::kDots ? "d" : "";
    label += std::to_string(m.id);
    const double font_scale = 0.4 * width + 0.1;
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font_scale, width, &baseline);
    const cv::Point origin(cvRound(cx) - size.width / 2, cvRound(cy) + size.height / 2);
    cv::putText(bgr, label, origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, white, width + 2, cv::LINE_AA);
    cv::putText(bgr, label, origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, blue, width, cv::LINE_AA);
  }
}

void drawTruthCorners(cv::Mat& bgr, const std::vector<std::vector<cv::Point2d>>& quads) {
  const cv::Scalar yellow(0, 220, 255);
  const double arm = 3.0;
  for (const auto& quad : quads) {
    for (const cv::Point2d& p : quad) {
      cv::line(bgr, fixedPoint(p.x - arm, p.y), fixedPoint(p.x + arm, p.y), yellow, 1, cv::LINE_AA, kShift);
      cv::line(bgr, fixedPoint(p.x, p.y - arm), fixedPoint(p.x, p.y + arm), yellow, 1, cv::LINE_AA, kShift);
    }
  }
}

}  // namespace fidpose::tools
