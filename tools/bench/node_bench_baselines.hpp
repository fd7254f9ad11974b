// SPDX-License-Identifier: Apache-2.0
#pragma once

// The baselines of `fidpose bench --node` (node_bench.hpp): per-frame detect + cv::solvePnP of the board,
// single-threaded on the calling thread, on frames rendered with the core renderer exactly as the sim
// source prerenders them (frames 0..N-1 of the scene, sensor realisation 0).

#include <string>
#include <vector>

#include "tools/bench/node_bench.hpp"

namespace fidpose::tools {

/// OpenCV's detectMarkers (corner refinement NONE and SUBPIX) + solvePnP (ITERATIVE) on the first
/// `frames` frames of `scene_path`, and AprilTag 3 (quad_decimate 1 and 2) + solvePnP on those of
/// `twin_scene_path` (the same scene with tag36h11 markers); every frame timed `passes` times (fewer when
/// a method has spent 10 s), after one untimed warm-up call per method. The caller pins the thread. Throws
/// ToolError when a scene cannot be read or rendered.
std::vector<BaselineRow> runNodeBaselines(const std::string& scene_path, const std::string& twin_scene_path,
                                          int frames, int passes);

/// The value at fraction `q` (0..1) of `values` (nearest rank); 0 for none.
double percentileOf(std::vector<double> values, double q);

}  // namespace fidpose::tools
