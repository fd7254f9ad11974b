// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/bench/bench_report.hpp"

namespace fidpose::tools {

/// One pose method on one case (all problems of the case, the same corners for every method).
struct PoseBenchRow {
  std::string case_label;  ///< "board 12 markers / 48 corners" or "single marker"
  std::string
      method;  ///< "fidpose", "opencv-iterative", "opencv-sqpnp", "opencv-ransac", "opencv-ippe-square"
  int problems = 0;
  int failures = 0;              ///< problems without a pose (the error statistics leave them out)
  double median_us = 0.0;        ///< median wall time of one call, microseconds
  double t_err_mm_median = 0.0;  ///< |t_true - t_hat|, millimetres
  double t_err_mm_p95 = 0.0;
  double r_err_deg_median = 0.0;  ///< angle of R_true * R_hat^T, degrees
  double r_err_deg_p95 = 0.0;
  bool has_covariance = false;  ///< the method gives a pose covariance
  int with_covariance = 0;      ///< poses that came with a covariance
  int ambiguous = 0;            ///< single-marker poses flagged ambiguous (fidpose only)
  int confident = 0;            ///< poses with a covariance, not flagged ambiguous
  /// Confident poses whose truth lies outside their 99.9 % ellipsoid (0.1 % of them for a Gaussian).
  int confident_outliers = 0;
  /// Of those, single-marker poses in the wrong branch of the planar pair: the truth nearer (Mahalanobis)
  /// the other solution. Confidently wrong; must not happen.
  int confident_flips = 0;
  /// Mean of e^T cov^-1 e over the confident poses (6 for an honest covariance); fidpose only. A pose
  /// flagged ambiguous states that its covariance describes only its own branch of the planar pair.
  double nees_mean = 0.0;
  double coverage95 = 0.0;   ///< fraction of the confident poses' truths inside their 95 % ellipsoid
  double time_ratio = 0.0;   ///< this method's median time / fidpose's on the same case
  double t_err_ratio = 0.0;  ///< this method's median translation error / fidpose's
  double r_err_ratio = 0.0;  ///< this method's median rotation error / fidpose's
};

/// Everything the pose section of `fidpose bench` measured.
struct PoseBenchResult {
  double p3p_ns = 0.0;  ///< mean nanoseconds per P3P solve (fidposeP3PNsPerSolve)
  int problems = 0;     ///< problems per case
  std::vector<PoseBenchRow> rows;
  std::vector<BenchTarget> targets;
};

/// Runs the pose benchmark single-threaded: P3P ns per solve; then, on `problems` synthetic problems per
/// case (pose_problems.hpp: a 3x4 board of 50 mm markers at 0.5-2 m and a single 50 mm marker at
/// 0.3-1 m, tilts up to 45 / 60 degrees, corner noise sigma 0.1-0.3 px per marker) fidpose's
/// TargetPoseEstimator (board) or estimateMarkerPose (single marker) against cv::solvePnP (ITERATIVE,
/// SQPNP, and IPPE_SQUARE for the single marker) and cv::solvePnPRansac, with time and pose error.
PoseBenchResult runPoseBench(int problems, std::uint64_t seed);

/// The targets of the issue, each with its measurement: P3P <= 500 ns per solve; the board's full pose
/// <= 50 us (median); on each case fidpose's median translation and rotation errors no larger than the
/// best OpenCV method's; a covariance for every pose, whose mean NEES (poses not flagged ambiguous) is
/// within 10 % of 6; no confidently flipped single-marker pose; outside-99.9 % poses within three binomial
/// standard deviations of 0.1 %.
std::vector<BenchTarget> poseBenchTargets(const PoseBenchResult& result);

/// The table, the notes on how it was measured and the targets ("holds" / "FAILS").
std::string poseBenchText(const PoseBenchResult& result);

/// JSON lines: {"p3p_ns_per_solve": x}, one {"pose_row": ...} per row, then {"pose_targets": [...]}.
std::string poseBenchJson(const PoseBenchResult& result);

}  // namespace fidpose::tools
