// SPDX-License-Identifier: Apache-2.0
#pragma once

// The ground truth of a node running the sim camera, for the poses it publishes over LCM (`fidpose
// monitor`, `fidpose eval --lcm-log`): the frames of one pass of the scene's trajectory, looked up by the
// pose's frame_seq. The sim source numbers its frames 0, 1, 2, ... and renders scene frame
// frame_seq mod (frames of one pass) when it loops, so a pass of the trajectory repeats with period
// `loopFrames()`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scene_spec.hpp"
#include "tools/common/io/truth_file.hpp"

namespace fidpose::tools {

/// The truth of every frame of one pass of a scene, from the scene file itself or from the truth file
/// `fidpose sim` wrote for it.
class LoopTruth {
 public:
  /// Reads a scene file (as `fidpose sim` does) and computes each frame's truth (no rendering). Throws
  /// ToolError naming the file and the problem.
  static LoopTruth fromScene(const std::string& scene_path);
  /// Reads a truth.jsonl written by `fidpose sim` (it must cover the whole pass the node loops over).
  static LoopTruth fromTruthFile(const std::string& truth_path);
  /// fromTruthFile for a file whose first non-blank character is '{' (JSON lines), else fromScene.
  static LoopTruth load(const std::string& path);

  /// Frames of one pass (the period of frame_seq when the source loops), >= 1: the scene's frames (also
  /// for a truth file written with `fidpose sim --frames` shorter than the scene, when its scene is next
  /// to it).
  [[nodiscard]] int loopFrames() const { return period_; }
  /// Frames that have a truth (loopFrames(), or fewer for a shortened truth file).
  [[nodiscard]] int truthFrames() const { return static_cast<int>(file_.frames.size()); }
  /// The scene frame that frame sequence number `frame_seq` shows: frame_seq mod loopFrames() (the sim
  /// source counts from 0). `loop_frames` > 0 overrides the period (a source replaying a prerendered
  /// prefix of the pass); frames past the truth are refused with -1.
  [[nodiscard]] int sceneFrame(std::int64_t frame_seq, int loop_frames = 0) const;
  /// The truth of scene frame `scene_frame` (0 <= scene_frame < truthFrames()).
  [[nodiscard]] const TruthFrame& frame(int scene_frame) const {
    return file_.frames[static_cast<std::size_t>(scene_frame)];
  }
  /// The truth as a truth file (header paths relative to `file().folder`; for a scene, the scene file's
  /// own name and no camera or map files: see writeInputs).
  [[nodiscard]] const TruthFile& file() const { return file_; }
  /// The index of the target to compare with: `name`, or the scene's only target when `name` is empty.
  /// Throws UsageError when the choice is ambiguous and ToolError when there is no such target.
  [[nodiscard]] int chooseTarget(const std::string& name) const;
  /// The scene (read from the scene file, or from the scene file next to the truth file); empty when the
  /// truth file's scene is missing.
  [[nodiscard]] const std::optional<SceneSpec>& scene() const { return spec_; }
  /// Where the pipeline's calibration and target `target`'s map are: next to the truth file, or, for a
  /// scene, written into `folder` (camera.yaml, <target>.map.yaml) by this call. Returns {camera, map}.
  std::pair<std::string, std::string> inputFiles(int target, const std::string& folder) const;
  /// The source the truth came from (for reports).
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool from_scene_ = false;
  int period_ = 1;
  TruthFile file_;
  std::optional<SceneSpec> spec_;
};

}  // namespace fidpose::tools
