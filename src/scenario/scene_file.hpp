// SPDX-License-Identifier: Apache-2.0
#pragma once

// Scene files: the YAML text of a bench scenario (format in scene_format.md), read into a SceneSpec with
// every marker, plate and trajectory sample resolved.

#include <string>
#include <string_view>

#include "scenario/scene_spec.hpp"

namespace fidpose::scenario {

/// Why a scene file was refused: where (1-based line and column of the value at fault, 0 when not tied
/// to one) and what, with the key path ("targets[1].trajectory.rate_deg_s").
struct SceneError {
  int line = 0;
  int column = 0;
  std::string path;
  std::string message;
  [[nodiscard]] bool ok() const { return message.empty(); }
  /// "line 12, column 7: targets[0].grid.side_m: must be a positive number (got -0.1)".
  [[nodiscard]] std::string toString() const;
};

/// Largest accepted frame count of a scene (all trajectories).
inline constexpr int kMaxSceneFrames = 1000000;

/// Reads a scene file's text. On success `spec` holds the resolved scene (placement errors drawn from
/// the scene's seed); on failure `spec` is untouched and the error names the first problem.
SceneError parseSceneFile(std::string_view text, SceneSpec* spec);

}  // namespace fidpose::scenario
