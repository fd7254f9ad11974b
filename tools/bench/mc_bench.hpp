// SPDX-License-Identifier: Apache-2.0
#pragma once

// The Monte Carlo section of `fidpose bench` (--monte-carlo): one frame of a bench scene rendered once,
// then N sensor-noise realisations of it, and on the same images fidpose's full pipeline (HostDetector +
// PoseStage target pose with covariance) against OpenCV's detectMarkers + solvePnP (and AprilTag 3 +
// solvePnP when the target's markers are tag36h11), single-threaded; then the wall-time target
// of `fidpose eval`'s Monte Carlo (monteCarloFrame on all cores).

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tools/bench/bench_report.hpp"

namespace fidpose::tools {

/// What to run.
struct McBenchOptions {
  std::string scene_path;  ///< the scene file (scene_format.md)
  int frame = -1;          ///< the frame to render; -1: the middle frame (frames / 2)
  int realisations = 200;  ///< noise realisations 1..N (frameNoiseSeed)
  std::string target;      ///< the target's name; empty: the first (or only) target
  int jobs = 1;            ///< threads of the wall-time target's run (monteCarloFrame)
};

/// One method over all realisations of the frame (the same images for every method).
struct McBenchRow {
  std::string method;  ///< e.g. "fidpose", "opencv-subpix+sqpnp", "apriltag3-dec1+iterative"
  int realisations = 0;
  int poses = 0;           ///< realisations that gave a pose (the error figures are over these)
  double median_ms = 0.0;  ///< median over realisations of detect + pose wall time, ms (render excluded)
  double median_detect_ms = 0.0;  ///< median of the detection call alone, ms
  /// RMS over the poses of the error [t_true - t_est] in the camera frame C, per axis x y z, millimetres.
  Eigen::Vector3d rms_position_mm = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// RMS of the rotation vector of R_true R_est^T in C, per axis x y z, degrees (DESIGN.md convention).
  Eigen::Vector3d rms_rotation_deg = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool has_covariance = false;  ///< the method reports a pose covariance (fidpose only)
  double mean_nees = std::numeric_limits<double>::quiet_NaN();   ///< 6 for an honest covariance
  double coverage95 = std::numeric_limits<double>::quiet_NaN();  ///< truths inside their 95 % ellipsoid
  double time_ratio = 0.0;  ///< this method's median_ms / fidpose's ("x fidpose")
};

/// Everything the Monte Carlo section measured.
struct McBenchResult {
  std::string scene_name;
  std::string target_name;
  std::string dictionary;  ///< the OpenCV dictionary the baselines detect, e.g. "DICT_6X6_250"
  int frame = 0;
  int width = 0;
  int height = 0;
  int map_markers = 0;      ///< markers of the target's map
  int visible_markers = 0;  ///< of them, drawn in the frame (the renderer's truth)
  int realisations = 0;
  double render_ms = 0.0;         ///< the clean image of the frame (blur, supersampling), once
  double noise_median_ms = 0.0;   ///< median per realisation of exposeFrame (sensor noise, 8-bit)
  std::vector<McBenchRow> rows;   ///< fidpose first
  std::string note;               ///< e.g. why AprilTag 3 has no rows; empty when none
  double pipeline_seconds = 0.0;  ///< monteCarloFrame's wall time, render + detect + pose of N
  int pipeline_jobs = 0;          ///< its threads
  int pipeline_poses = 0;         ///< its realisations that gave a pose
  BenchTarget target;             ///< pipeline_seconds <= 5 s
};

/// Runs the section (see the header comment); progress lines go to stderr. Throws ToolError when the
/// scene cannot be read or rendered, the frame or target does not exist, or a temporary file cannot be
/// written (the pipeline's camera and map files go to a temporary folder, removed afterwards).
McBenchResult runMcBench(const McBenchOptions& options);

/// The table, the render line, the notes and the target line ("holds" / "FAILS").
std::string mcBenchText(const McBenchResult& result);

/// JSON lines: {"mc_frame": ...} (scene, frame, render times), one {"mc_row": ...} per row, then
/// {"mc_targets": [...]}.
std::string mcBenchJson(const McBenchResult& result);

}  // namespace fidpose::tools
