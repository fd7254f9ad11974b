// SPDX-License-Identifier: Apache-2.0
#pragma once

// `fidpose eval`'s Monte Carlo: one frame of the scene re-rendered with N independent sensor-noise
// realisations, each through the full pipeline (detector and target pose, as `fidpose detect --map`
// runs them), and the actual dispersion of the estimates set against the uncertainty the pipeline
// propagated.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "detect/detector.hpp"
#include "metrology/consistency.hpp"
#include "scenario/scene_spec.hpp"

namespace fidpose::tools {

/// Most noise realisations of one Monte Carlo frame (`fidpose eval --monte-carlo`, `fidpose bench
/// --monte-carlo --realisations`). Each keeps its error and covariance (~350 bytes) and takes tens of
/// milliseconds to render and run: 100000 is hours of work in a few tens of MB.
inline constexpr int kMaxMonteCarloRealisations = 100000;
/// Most threads of a Monte Carlo (`fidpose eval --jobs`); memory bounds them further
/// (checkMonteCarloMemory).
inline constexpr int kMaxMonteCarloJobs = 256;

/// What one Monte Carlo thread allocates for `spec`, bytes: the renderer's buffers
/// (scenarioRendererBytes: about 28 bytes per pixel at supersample K = 1, 20 K^2 + 4 K + 8 above, 4 K^2
/// more with motion blur), the 8-bit image, and the detector's buffers (kDetectorBytesPerPixel).
/// 1280 x 960 at K = 4 with motion blur is ~0.5 GB.
std::size_t monteCarloJobBytes(const SceneSpec& spec);

/// The detector's and pose stage's buffers of one Monte Carlo thread per image pixel, bytes, with a margin:
/// measured as the peak resident size one more thread adds (`fidpose eval --jobs 1, 2, 4` at 960 x 720,
/// supersample 1: ~32 bytes per pixel, the renderer's 28 and ~4 more).
inline constexpr std::size_t kDetectorBytesPerPixel = 8;

/// The machine's physical memory (sysconf _SC_PHYS_PAGES x _SC_PAGE_SIZE), bytes; 0 when unknown.
std::size_t physicalMemoryBytes();

/// Throws UsageError naming `option` when `jobs` threads (at most `realisations` run) of
/// monteCarloJobBytes(spec) each need more than the machine's physical memory.
void checkMonteCarloMemory(const SceneSpec& spec, int jobs, int realisations, const std::string& option);

/// What the Monte Carlo of one frame found.
struct MonteCarloFrame {
  int frame = 0;
  int realisations = 0;  ///< renders
  int estimated = 0;     ///< renders that gave a pose
  /// Errors (DESIGN.md convention) of the estimates against the truth, and their covariances.
  std::vector<ErrorSample> samples;
  /// NEES, 95 % coverage, actual dispersion vs propagated sigma over the realisations.
  std::optional<ConsistencySummary> consistency;
  double seconds = 0.0;  ///< wall time of render + detect + pose of all realisations
};

/// The detector settings that find a map's markers: its dictionaries (at most four) and dot markers.
DetectorParams detectorParamsForMap(const MarkerMap& map);

/// Runs N = `realisations` renders (realisations 1..N, frameNoiseSeed) of frame `frame` of
/// `spec` through the pipeline with the calibration file `camera_path` and the map file `map_path` of
/// target `target`, on `jobs` threads. Deterministic: the result does not depend on `jobs`. Throws
/// ToolError when the frame cannot be rendered or the files read.
MonteCarloFrame monteCarloFrame(const SceneSpec& spec, int target, const std::string& camera_path,
                                const std::string& map_path, int frame, int realisations, int jobs);

}  // namespace fidpose::tools
