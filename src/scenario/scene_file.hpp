// SPDX-License-Identifier: Apache-2.0
#pragma once

// Scene files: the YAML text of a bench scenario (format in scene_format.md), read into a SceneSpec with
// every marker, plate and trajectory sample resolved.

#include <cstdint>
#include <string_view>

#include "core/parse_error.hpp"
#include "scenario/scene_spec.hpp"

namespace fidpose {

// The limits of a scene file, checked when it is read (scene_format.md, "Limits"), so that what a scene
// asks for fits in memory before anything is allocated for it.

/// Largest frame count of a scene (its longest trajectory, runs included): 100000, over 55 minutes at
/// 30 frames per second. Each target holds a sample per frame (about 220 bytes).
inline constexpr int kMaxSceneFrames = 100000;

/// Largest supersampled pixel count of one frame, width x height x supersample^2: 2^26 (8192 x 8192 at
/// supersample 1, 4096 x 4096 at 2, 2048 x 2048 at 4, 1024 x 1024 at 8). A renderer allocates at most
/// kRendererBytesPerSupersampledPixel bytes per supersampled pixel (scenario_renderer.hpp,
/// scenarioRendererBytes), so one rendering thread stays within 2 GiB.
inline constexpr std::int64_t kMaxSceneSupersampledPixels = std::int64_t{1} << 26;

/// Bytes a renderer allocates per supersampled pixel, at most (k = 1 with motion blur: the rasteriser's
/// two double accumulators, the clean, blurred, blur-pass and sub-exposure float images).
inline constexpr std::int64_t kRendererBytesPerSupersampledPixel = 32;

/// Most targets in a scene. With kMaxSceneFrames, the trajectories hold at most 1.6 million samples
/// (about 350 MB).
inline constexpr int kMaxSceneTargets = 16;

/// Most markers on one target: a marker map's default capacity (MarkerMap::kDefaultCapacity), so that the
/// map `fidpose sim` writes for it loads in `fidpose detect` and the node.
inline constexpr int kMaxTargetMarkers = 1024;

/// Most markers in a scene, all targets together (the renderer's truth per frame).
inline constexpr int kMaxSceneMarkers = 4096;

/// Most marker truth entries of a scene, frames x markers: `fidpose sim` holds the truth of every frame
/// until it writes truth.jsonl (about 300 bytes per entry: 2^22 is ~1.2 GB).
inline constexpr std::int64_t kMaxSceneTruthEntries = std::int64_t{1} << 22;

/// Largest |coordinate| of a position in a scene (a target's or the camera's pose, a marker's place, a
/// pivot or centre), metres: a bench, not a planet. Also the bound of angles in degrees and directions.
inline constexpr double kMaxScenePositionM = 1e4;

/// Largest size in a scene (a marker's side, a plate's or box's edge, a radius), metres.
inline constexpr double kMaxSceneSizeM = 100;

/// Reads a scene file's text (text/yaml.hpp, text/fields.hpp). On success `spec` holds the resolved scene
/// (placement errors drawn from the scene's seed); on failure `spec` is untouched and the error names the
/// first problem, its key path, line and column: "targets[1].trajectory.rate_deg_s: must be a number in
/// [-36000, 36000], not '4e5' (line 23, column 19)".
ParseError parseSceneFile(std::string_view text, SceneSpec* spec);

}  // namespace fidpose
