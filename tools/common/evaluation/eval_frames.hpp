// SPDX-License-Identifier: Apache-2.0
#pragma once

// `fidpose eval`'s per-frame comparison: each pipeline pose against the truth of its frame, with the
// propagated uncertainty and the influencing parameters, and the summaries over a sequence.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "map/marker_map.hpp"
#include "metrology/consistency.hpp"
#include "metrology/error_stats.hpp"
#include "metrology/influencing_params.hpp"
#include "metrology/iso9283.hpp"
#include "metrology/pose_errors.hpp"
#include "tools/common/io/pose_log.hpp"
#include "tools/common/io/truth_file.hpp"

namespace fidpose::tools {

/// One frame of the evaluated sequence.
struct FrameResult {
  int frame = 0;
  std::string image;
  std::int64_t utime = 0;
  int pose_index = -1;
  int run = 0;
  int markers_visible = 0;  ///< markers of the target entirely in the image (truth)
  int markers_matched = 0;  ///< map markers the pipeline detected
  int inliers = 0;          ///< markers the pose used
  bool has_estimate = false;
  std::string failure;  ///< why there is no estimate
  Pose T_true = Pose::Identity();
  Pose T_est = Pose::Identity();
  Matrix6d cov = Matrix6d::Zero();  ///< the pipeline's covariance (DESIGN.md convention)
  /// Why `cov` is not usable (covarianceProblem); empty when it is. A flagged frame keeps its errors but
  /// has no sigmas, NEES or coverage, and the report counts and names it.
  std::string covariance_problem;
  PoseErrors errors;
  std::optional<ReportedSigmas> sigmas;  ///< per-axis sigmas of the reported errors
  CovarianceCheck check;
  std::optional<InfluencingParams> influence;
  double rotation_sigma_rad = 0.0;  ///< RU: sqrt(trace) of the rotation block
  double position_sigma_m = 0.0;    ///< PU: sqrt(trace) of the position block
  /// The noise model behind `cov` as the pipeline recorded it (LoggedPose; NaN when it did not).
  double tone_gamma = std::numeric_limits<double>::quiet_NaN();
  double variance_factor = std::numeric_limits<double>::quiet_NaN();
};

/// Largest variance taken as an uncertainty (m^2 or rad^2): a sigma above 1000 m or 1000 rad says nothing
/// about a pose seen by a camera, and its NEES would be ~0.
inline constexpr double kMaxUsableVariance = 1e6;

/// Why a reported pose covariance cannot be used for sigmas, NEES and coverage: "not finite", "not
/// symmetric", "not positive definite (smallest eigenvalue ...)", "nearly singular (...)" (smallest
/// eigenvalue at most 1e-12 of the largest, as checkCovariance), "absurdly large (... variance ...)"
/// (above kMaxUsableVariance). Empty when it is usable.
std::string covarianceProblem(const Matrix6d& cov);

/// The frames of `frames` with an estimate whose covariance is flagged (covarianceProblem).
std::vector<const FrameResult*> flaggedCovariances(const std::vector<FrameResult>& frames);

/// One line naming the flagged frames and why ("2 pose(s) with an unusable covariance, left out of the
/// sigmas, NEES and coverage: frame 0 (not positive definite ...), frame 3 (...)"); at most `listed`
/// frames named, then "and N more". Empty when none is flagged.
std::string flaggedCovarianceLine(const std::vector<FrameResult>& frames, std::size_t listed = 10);

/// Checks that the pipeline's output `log` (read from `log_path`) is of the sequence of `truth` (read from
/// `truth_path`) before its lines are paired by image file name. `fidpose detect` writes no scene id, so
/// the scene is identified by what its lines do carry: every line's "width" x "height" must be the truth
/// header's image size, and the folder of the lines' images, when it is found (the image path as given,
/// then relative to the log's folder) and is not the truth's folder, must hold no truth.jsonl of another
/// render (scene name, seed, frames or image size differ). Throws ToolError naming both files and what
/// differs. Returns notes for stderr: what could not be checked (a line without a size, an images' folder
/// not found or without a truth.jsonl).
std::vector<std::string> checkSameSequence(const TruthFile& truth, const std::string& truth_path,
                                           const std::vector<LoggedFrame>& log, const std::string& log_path);

/// Pairs every line of the pipeline's output with its truth frame (by image file name) for target
/// `target` (an index of the truth header), and computes errors, sigmas and influencing parameters (over
/// the corners of the markers the pose used, at their map positions seen from the true pose). Throws
/// ToolError when a line's image is not in the truth or appears twice, naming both files.
std::vector<FrameResult> evaluateFrames(const TruthFile& truth, int target, const MarkerMap& map,
                                        const std::vector<LoggedFrame>& log, const std::string& log_path);

/// Summaries over the frames with an estimate.
struct SequenceSummary {
  int frames = 0;                ///< frames evaluated
  int estimated = 0;             ///< frames with a pose
  int unusable_covariances = 0;  ///< of them, with a flagged covariance (FrameResult::covariance_problem)
  std::array<std::optional<AxisStats>, 3> position_mm;         ///< error per axis, mm
  std::array<std::optional<AxisStats>, 3> rotation_deg;        ///< Z-Y-X angle error per axis, deg
  std::optional<AxisStats> position_norm_mm;                   ///< |position error|, mm
  std::optional<AxisStats> rotation_angle_deg;                 ///< total rotation angle, deg
  std::array<std::optional<AxisStats>, 3> sigma_position_mm;   ///< the pipeline's sigma per axis, mm
  std::array<std::optional<AxisStats>, 3> sigma_rotation_deg;  ///< its Z-Y-X angle sigma per axis, deg
  std::optional<ConsistencySummary> consistency;               ///< NEES, coverage over the frames
};

SequenceSummary summarise(const std::vector<FrameResult>& frames);

/// ISO 9283 figures of one nominal pose of a pose table (frames of all runs together).
struct IsoPoseResult {
  int pose_index = 0;
  Iso9283Pose iso;
};

/// ISO 9283 per pose (poses with at least two estimates) and the Stewart-platform paper's run-to-run
/// repeatability (when every pose has estimates in at least two runs).
struct RepeatabilityResult {
  std::vector<IsoPoseResult> poses;
  std::optional<RunRepeatability> runs;
  std::vector<int> run_pose_indices;  ///< the pose index of each entry of runs->range_by_pose
};

RepeatabilityResult repeatability(const std::vector<FrameResult>& frames);

}  // namespace fidpose::tools
