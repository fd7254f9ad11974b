// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>

#include "detect/detection.hpp"

namespace fidpose::tools {

/// Draws each marker on a BGR image: its quadrilateral outline (green), corner 0 marked (red square),
/// and its id (with "d" for a dot marker) near the centre (blue on white). Line widths scale with the
/// image size so that overlays stay legible on large frames.
void drawMarkers(cv::Mat& bgr, const std::vector<MarkerDetection>& markers);

/// Draws ground-truth corners as small yellow crosses (used by the demo's synthetic scene).
void drawTruthCorners(cv::Mat& bgr, const std::vector<std::vector<cv::Point2d>>& quads);

}  // namespace fidpose::tools
