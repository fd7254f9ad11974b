// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dict/dictionary.hpp"
#include "sim/renderer.hpp"
#include "tools/common/pipeline/truth_match.hpp"

namespace fidpose::tools {

/// A rendered frame of random markers (buildRandomMarkerScene) through an undistorted camera.
struct SyntheticSpec {
  int width = 1280;
  int height = 960;
  int markers = 12;
  DictionaryId dictionary = DictionaryId::DICT_APRILTAG_36h11;
  double side_px_min = 24.0;  ///< nominal marker side range, pixels (log-uniform)
  double side_px_max = 200.0;
  double max_tilt_rad = 1.0471975511965976;  ///< up to 60 degrees
  double focal_px = 0.0;                     ///< 0: the image width
  double noise_sigma = 2.0;                  ///< grey levels
  double blur_sigma_px = 0.6;
};

/// A rendered frame and its exact truth (marker ids and outer corners, OpenCV convention and order).
struct SyntheticFrame {
  cv::Mat grey;  ///< 8-bit, owns its pixels
  std::vector<LabelledQuad> truth;
};

/// Renders synthetic frames with the core renderer; deterministic by seed. The renderer is sized for
/// the largest frame asked so far.
class SyntheticRenderer {
 public:
  /// Renders one frame of `spec` with `seed` (scene layout, ids, poses, background and noise all follow
  /// from it). Throws ToolError when the renderer rejects the request.
  SyntheticFrame render(const SyntheticSpec& spec, std::uint64_t seed);

 private:
  Renderer renderer_;
  Scene scene_;
  int max_width_ = 0;
  int max_height_ = 0;
};

}  // namespace fidpose::tools
