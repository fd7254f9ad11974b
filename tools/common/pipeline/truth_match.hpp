// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include "core/geometry2d.hpp"

namespace fidpose::tools {

/// A marker as an id and four corners (pixels, OpenCV convention and corner order), from a detector or
/// from ground truth.
struct LabelledQuad {
  int id = -1;
  std::array<Point2, 4> corners{};
};

/// Detections scored against ground truth, summed over any number of frames.
struct MatchScore {
  int truth_markers = 0;  ///< markers in the truth
  int matched = 0;        ///< truth markers found with the right id
  int false_positives =
      0;  ///< detections matched to no truth marker (wrong id, nowhere near one, duplicates)
  double corner_sq_err_sum = 0.0;  ///< sum over matched corners of the squared distance, px^2
  int corners = 0;                 ///< matched corners
  double max_corner_err = 0.0;     ///< largest corner distance, px
  double sum_dx = 0.0;  ///< sum of signed x errors (detected - truth), px: shows a systematic offset
  double sum_dy = 0.0;  ///< sum of signed y errors, px

  [[nodiscard]] double recall() const {
    return truth_markers ? static_cast<double>(matched) / truth_markers : 1.0;
  }
  [[nodiscard]] double cornerRmsPx() const;
  [[nodiscard]] double meanDx() const { return corners ? sum_dx / corners : 0.0; }
  [[nodiscard]] double meanDy() const { return corners ? sum_dy / corners : 0.0; }
  MatchScore& operator+=(const MatchScore& other);
};

/// Matches `found` to `truth` by id and nearest centre (a detection matches a truth marker of the same id
/// whose centre lies within half its mean side; pairs are taken closest first, each marker at most once)
/// and compares matched corners in order. With `any_rotation` the best of the four cyclic corner orders
/// is used (rotation-symmetric markers).
MatchScore matchToTruth(const std::vector<LabelledQuad>& truth, const std::vector<LabelledQuad>& found,
                        bool any_rotation = false);

}  // namespace fidpose::tools
