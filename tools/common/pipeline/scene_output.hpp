// SPDX-License-Identifier: Apache-2.0
#pragma once

// What `fidpose sim` writes next to the frames, and what `fidpose eval` reads back to re-render them:
// the scene file, the pipeline's calibration, each target's map, and the per-frame truth.

#include <string>

#include "scenario/scene_frames.hpp"
#include "scenario/scene_spec.hpp"
#include "sim/marker_truth.hpp"
#include "tools/common/io/truth_file.hpp"

namespace fidpose::tools {

/// Reads and resolves a scene file; throws ToolError "<path>: line L, column C: key.path: problem".
SceneSpec loadScene(const std::string& path, std::string* text = nullptr);

/// OpenCV FileStorage YAML of a radial-tangential camera (image size, camera_matrix, 8 coefficients),
/// numbers in full precision; `fidpose detect --camera` reads it.
std::string cameraFileText(const PinholeRadtan& camera);

/// The marker map file of a target (its nominal markers), version 0, named after the target.
std::string targetMapText(const TargetSpec& target);

/// The truth of frame `frame` from the builder's truth and the renderer's marker truth (Scene::markers
/// order, as `owners`).
TruthFrame truthFrame(const SceneSpec& spec, const FrameTruth& truth, const MarkerTruth* markers,
                      int marker_count, const std::string& image);

/// The file name of frame k: frame_000000.png.
std::string frameFileName(int frame);

}  // namespace fidpose::tools
