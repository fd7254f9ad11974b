// SPDX-License-Identifier: Apache-2.0
#pragma once

// Scene files: the YAML text of a bench scenario (format in scene_format.md), read into a SceneSpec with
// every marker, plate and trajectory sample resolved.

#include <string_view>

#include "core/parse_error.hpp"
#include "scenario/scene_spec.hpp"

namespace fidpose {

/// Largest accepted frame count of a scene (all trajectories).
inline constexpr int kMaxSceneFrames = 1000000;

/// Reads a scene file's text (text/yaml.hpp, text/fields.hpp). On success `spec` holds the resolved scene
/// (placement errors drawn from the scene's seed); on failure `spec` is untouched and the error names the
/// first problem, its key path, line and column: "targets[1].trajectory.rate_deg_s: must be a number in
/// [-36000, 36000], not '4e5' (line 23, column 19)".
ParseError parseSceneFile(std::string_view text, SceneSpec* spec);

}  // namespace fidpose
