// SPDX-License-Identifier: Apache-2.0
#pragma once

// Scoring of detections against a renderer's ground truth, shared by the synthetic detector tests.

#include <cmath>
#include <vector>

#include "detect/detector.hpp"
#include "sim/marker_truth.hpp"

namespace fidpose::test {

/// Totals over many frames.
struct Score {
  int eligible = 0;         ///< visible markers in the stated range (side, tilt)
  int found = 0;            ///< eligible markers detected with the right id
  int false_positives = 0;  ///< detections matching no rendered marker (wrong id, or nowhere near one)
  double sum_err2 = 0.0;    ///< squared corner errors (px^2, both axes) of eligible detections
  double sum_sigma2 = 0.0;  ///< reported per-axis variances (px^2, both axes) of the same corners
  int corners = 0;
  double worst_px = 0.0;

  [[nodiscard]] double recall() const { return eligible ? static_cast<double>(found) / eligible : 0.0; }
  /// RMS corner error per corner (Euclidean), px.
  [[nodiscard]] double cornerRms() const { return corners ? std::sqrt(sum_err2 / corners) : 0.0; }
  /// RMS of the error over the RMS of the reported sigma (1 = honest).
  [[nodiscard]] double sigmaRatio() const { return sum_sigma2 > 0 ? std::sqrt(sum_err2 / sum_sigma2) : 0.0; }
};

/// Which rendered markers count for recall and accuracy.
struct Eligibility {
  double min_side_px = 24.0;
  double max_tilt_rad = 60.0 * M_PI / 180.0;
};

/// Adds one frame: matches each detection to the rendered marker of the same kind, dictionary and id whose
/// corner 0 is within 3 px, in the printed corner order (any cyclic order for dot markers).
inline void scoreFrame(const FixedVector<MarkerDetection>& detections, const FixedVector<MarkerTruth>& truth,
                       const Eligibility& el, Score* score) {
  std::vector<bool> matched(detections.size(), false);
  for (const MarkerTruth& t : truth) {
    if (!t.visible) continue;
    const bool eligible = t.side_px >= el.min_side_px && t.view_angle_rad <= el.max_tilt_rad + 1e-12;
    score->eligible += eligible;
    for (std::size_t i = 0; i < detections.size(); ++i) {
      const MarkerDetection& d = detections[i];
      const bool same_kind = (d.kind == MarkerKind::kDots) == (t.style == MarkerStyle::kDots);
      if (matched[i] || !same_kind || d.id != t.id) continue;
      if (d.kind == MarkerKind::kDictionary && d.dictionary != t.dictionary) continue;
      // A dot marker's corners come in an arbitrary cyclic order (its vertex order is the pose stage's to
      // resolve): take the shift that fits.
      int shift = 0;
      if (d.kind == MarkerKind::kDots) {
        double best = 1e300;
        for (int k = 0; k < 4; ++k) {
          const Point2 e = d.corners[k] - t.corners[0];
          if (dot(e, e) < best) {
            best = dot(e, e);
            shift = k;
          }
        }
      }
      const Point2 e0 = d.corners[shift] - t.corners[0];
      if (dot(e0, e0) > 9.0) continue;
      matched[i] = true;
      if (!eligible) break;
      ++score->found;
      for (int c = 0; c < 4; ++c) {
        const Point2 e = d.corners[(c + shift) % 4] - t.corners[c];
        const double e2 = dot(e, e);
        score->sum_err2 += e2;
        score->sum_sigma2 += 2.0 * d.corner_sigma_px[c] * d.corner_sigma_px[c];
        score->worst_px = std::max(score->worst_px, std::sqrt(e2));
        ++score->corners;
      }
      break;
    }
  }
  for (bool m : matched) score->false_positives += !m;
}

}  // namespace fidpose::test
