// SPDX-License-Identifier: Apache-2.0
#pragma once

// `fidpose eval`'s report: the per-frame results, summaries, Monte Carlo, ISO 9283 figures and the
// influencing-parameter correlation table of a rendered sequence, written as CSV files, SVG plots and one
// Markdown page (report.md) that links them.
//
// Conventions of everything written: errors are estimate - truth in the camera frame C (positions in mm,
// Z-Y-X angles roll_x / pitch_y / yaw_z in degrees) unless a column says otherwise; sigmas are propagated
// from the pipeline's covariance (DESIGN.md convention); NEES and coverage as in metrology/consistency.hpp.
//
//     EvalReportInput in;
//     in.frames = evaluateFrames(truth, target, map, log, log_path);
//     in.summary = summarise(in.frames);
//     in.repeatability = repeatability(in.frames);
//     const std::string md = writeEvalReport(in, "out/report");  // out/report/report.md
//     std::cout << evalSummaryText(in, md);

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "metrology/correlation.hpp"
#include "tools/common/evaluation/eval_frames.hpp"
#include "tools/common/pipeline/monte_carlo.hpp"

namespace fidpose::tools {

/// Everything the report shows, as `fidpose eval` computed it.
struct EvalReportInput {
  std::string scene_name;   ///< the scene (or sequence) evaluated
  std::string target_name;  ///< the target whose pose was evaluated
  std::string truth_path;   ///< the truth file read
  std::string log_path;     ///< the pipeline's pose log read
  std::vector<FrameResult> frames;
  SequenceSummary summary;
  RepeatabilityResult repeatability;
  std::vector<MonteCarloFrame> monte_carlo;  ///< empty when no Monte Carlo was run
};

/// The influencing parameters of the spacecraft marker-mapping paper, in its table's order, one series
/// per parameter over `frames` (ASCII names "alpha", "beta", "alpha2", "alpha3", "LongZ", "TransvX",
/// "DistBar", "Npoints", "DistBC"): angles in degrees, distances in metres, Npoints a count. NaN where a
/// frame has no value (no estimate, no influence, alpha2 without rotation, alpha3 without translation).
std::vector<NamedSeries> influenceParameterSeries(const std::vector<FrameResult>& frames);

/// The measured quantities of the paper's table over `frames`: "RE" (errors.rotation_angle_rad, in
/// degrees), "RU" (rotation_sigma_rad, degrees), "PE" (errors.position_error_norm_m, mm), "PU"
/// (position_sigma_m, mm). NaN for frames without an estimate.
std::vector<NamedSeries> influenceQuantitySeries(const std::vector<FrameResult>& frames);

/// The correlation table (rows RE, RU, PE, PU; entries sorted by |r|) of the quantities against the
/// parameters (correlationTable). Empty when the table cannot be formed.
std::optional<std::vector<CorrelationRow>> influenceCorrelations(const std::vector<FrameResult>& frames);

/// The paper's label of a parameter for Markdown: "alpha" -> "α", "alpha2" -> "α2", "beta" -> "β", the
/// others unchanged; with the "1/" prefix when the entry is the inverse.
std::string markdownParameterLabel(const CorrelationEntry& entry);

/// The unit of a parameter series of influenceParameterSeries ("deg", "m", "" for Npoints).
std::string influenceParameterUnit(const std::string& name);

/// The correlation table laid out as the paper's (rows RE, RU, PE, PU; columns 1st, 2nd, ...; cells such
/// as "1/α 0.54", "n/a" for a parameter without r), as Markdown lines.
std::string correlationMarkdown(const std::vector<CorrelationRow>& rows);

/// correlations.csv: quantity, rank (1 = largest |r|), parameter (ASCII label, "1/alpha"), r (empty when
/// not available), pairs. Only the header when no entry has an r.
std::string correlationsCsv(const std::vector<CorrelationRow>& rows);

/// frames.csv: one row per frame (ids, counts, errors in mm/deg, propagated sigmas in mm/deg, NEES,
/// inside_95, cov_problem: why the covariance is not usable, empty when it is; the influencing parameters in
/// deg/m). Empty fields where a value is not available.
std::string framesCsv(const std::vector<FrameResult>& frames);

/// monte_carlo.csv: per Monte Carlo frame and axis (x, y, z in mm; rx, ry, rz the rotation vector in
/// deg): bias (estimate - truth), actual std, RMS, mean propagated sigma, std/sigma, 95 % interval
/// coverage, and the frame's mean NEES and 95 % ellipsoid fraction.
std::string monteCarloCsv(const std::vector<MonteCarloFrame>& monte_carlo);

/// repeatability.csv: ISO 9283 per pose (AP_P, AP_x/y/z mm, AP_a/b/c deg, RP_l mm, RP_a/b/c deg) and
/// the run-to-run range of the run mean errors per pose and axis (mm, deg; empty when not available).
std::string repeatabilityCsv(const RepeatabilityResult& repeatability);

/// One SVG plot of the report: its file name inside plots/, a caption, the document.
struct ReportPlot {
  std::string file;
  std::string caption;
  std::string svg;
};

/// The report's plots: position and rotation errors over the frames with the ±2σ bands of the propagated
/// sigmas, one RE/PE scatter per influencing parameter (when any frame has them), and the position
/// errors (x against z) of the first Monte Carlo frame with estimates, with the propagated and the
/// actual 95 % ellipses.
std::vector<ReportPlot> evalPlots(const EvalReportInput& in);

/// What the pipeline recorded of the noise model behind its covariances, over the frames with an estimate.
struct NoiseModelSummary {
  int estimates = 0;
  int recorded = 0;                 ///< estimates with the model recorded (tone curve and variance factor)
  std::vector<double> tone_gammas;  ///< the distinct tone curves the corners were fitted through, ascending
  int scaled = 0;                   ///< estimates whose corner covariances were scaled (variance factor > 1)
  double median_factor = 1.0;       ///< median variance factor of the scaled ones
  double max_factor = 1.0;
};
NoiseModelSummary noiseModelSummary(const std::vector<FrameResult>& frames);

/// The noise model in words: where the corner covariance comes from (the edge fits' residuals, the
/// correlation-robust ratio), the tone curve and how often the a-posteriori variance factor scaled it; or
/// that the pipeline did not record it. One paragraph, Markdown (`markdown`) or one plain line.
std::string noiseModelText(const NoiseModelSummary& s, bool markdown);

/// The Markdown page of the report; `plots` are linked as plots/<file>.
std::string evalReportMarkdown(const EvalReportInput& in, const std::vector<ReportPlot>& plots);

/// Creates `dir` and `dir/plots` and writes report.md, frames.csv, monte_carlo.csv, correlations.csv,
/// repeatability.csv and the plots (files already there are overwritten). Returns the path of report.md.
/// Throws ToolError when a folder or file cannot be written.
std::string writeEvalReport(const EvalReportInput& in, const std::filesystem::path& dir);

/// A short terminal summary (about a dozen lines, each ending in '\n'): frames and estimates, RMS errors
/// per axis, the sequence's NEES and coverage, the Monte Carlo figures, the three strongest influencing
/// parameters of RE and PE, and the report's path.
std::string evalSummaryText(const EvalReportInput& in, const std::string& report_path);

}  // namespace fidpose::tools
