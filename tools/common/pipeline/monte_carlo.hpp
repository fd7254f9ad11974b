// SPDX-License-Identifier: Apache-2.0
#pragma once

// `fidpose eval`'s Monte Carlo: one frame of the scene re-rendered with N independent sensor-noise
// realisations, each through the full pipeline (detector and target pose, as `fidpose detect --map`
// runs them), and the actual dispersion of the estimates set against the uncertainty the pipeline
// propagated.

#include <optional>
#include <string>
#include <vector>

#include "detect/detector.hpp"
#include "metrology/consistency.hpp"
#include "scenario/scene_spec.hpp"

namespace fidpose::tools {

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
