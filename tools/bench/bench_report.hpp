// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

namespace fidpose::tools {

/// One detector on one benchmark case (all frames of the case).
struct BenchRow {
  int width = 0;
  int height = 0;
  int markers_asked = 0;  ///< markers per frame the scene builder was asked for
  int frames = 0;
  std::string detector;
  double median_ms = 0.0;      ///< median over frames of the detection call's wall time
  double recall = 0.0;         ///< truth markers found with the right id / truth markers
  int truth_markers = 0;       ///< over all frames
  int false_positives = 0;     ///< over all frames
  double corner_rms_px = 0.0;  ///< over matched corners; NaN when nothing matched
  double max_corner_err_px = 0.0;
  double mean_dx_px = 0.0;  ///< mean signed corner error, x (a systematic offset shows here)
  double mean_dy_px = 0.0;
  double fidpose_speedup = 0.0;  ///< this detector's median time / fidpose's on the same case

  [[nodiscard]] std::string caseLabel() const;  ///< e.g. "1280x960/12"
};

/// One of the targets (1280x960, 12 markers) and whether it held.
struct BenchTarget {
  std::string what;  ///< e.g. "fidpose recall >= 0.99"
  double measured = 0.0;
  double limit = 0.0;
  bool holds = false;
};

/// The fixed-width table of all rows (one block per case).
std::string benchTable(const std::vector<BenchRow>& rows);

/// Checks the targets on the 1280x960/12 case: fidpose recall >= 0.99, corner RMS <= 0.08 px, median time
/// <= 1/3 of opencv-default's and <= 1/8 of apriltag3-dec2's. Empty when that case was not run.
std::vector<BenchTarget> benchTargets(const std::vector<BenchRow>& rows);

/// Human-readable lines, one per target: "target ...: measured ... (limit ...): holds|FAILS".
std::string targetsText(const std::vector<BenchTarget>& targets);

/// JSON lines: one {"row": ...} object per row, then one {"targets": [...]} line.
std::string benchJson(const std::vector<BenchRow>& rows, const std::vector<BenchTarget>& targets);

}  // namespace fidpose::tools
