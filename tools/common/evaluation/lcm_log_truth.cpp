// SPDX-License-Identifier: Apache-2.0
#include "tools/common/evaluation/lcm_log_truth.hpp"

#include <filesystem>
#include <fstream>

#include "platform/files/text_file.hpp"
#include "scenario/scene_frames.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"
#include "tools/common/pipeline/scene_output.hpp"

namespace fidpose::tools {
namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
  writeFileAtomically(path, text);
}

}  // namespace

LoopTruth LoopTruth::fromScene(const std::string& scene_path) {
  LoopTruth t;
  t.path_ = scene_path;
  t.from_scene_ = true;
  t.spec_ = loadScene(scene_path);
  const SceneSpec& spec = *t.spec_;
  if (spec.frames <= 0) throw ToolError(scene_path + ": the scene has no frames");
  TruthHeader& h = t.file_.header;
  h.scene = std::filesystem::path(scene_path).filename().string();
  h.scene_name = spec.name;
  h.seed = spec.seed;
  h.frames = spec.frames;
  h.width = spec.camera.camera.width;
  h.height = spec.camera.camera.height;
  h.camera = "camera.yaml";
  for (const TargetSpec& target : spec.targets) h.targets.push_back({target.name, target.name + ".map.yaml"});
  t.file_.folder = std::filesystem::path(scene_path).parent_path().string();
  std::vector<Scene> scenes;
  FrameTruth truth;
  for (int k = 0; k < spec.frames; ++k) {
    buildFrame(spec, k, &scenes, &truth);
    t.file_.frames.push_back(truthFrame(spec, truth, nullptr, 0, frameFileName(k)));
  }
  t.period_ = spec.frames;
  return t;
}

LoopTruth LoopTruth::fromTruthFile(const std::string& truth_path) {
  LoopTruth t;
  t.path_ = truth_path;
  t.file_ = TruthFile::load(truth_path);
  if (t.file_.frames.empty()) throw ToolError(truth_path + ": the truth file has no frames");
  for (std::size_t k = 0; k < t.file_.frames.size(); ++k) {
    if (t.file_.frames[k].frame != static_cast<int>(k)) {
      throw ToolError(truth_path + ": frame " + std::to_string(t.file_.frames[k].frame) + " at position " +
                      std::to_string(k) + ": the truth must list the frames 0, 1, 2, ... of one pass");
    }
  }
  const std::filesystem::path scene =
      std::filesystem::path(t.file_.folder.empty() ? "." : t.file_.folder) / t.file_.header.scene;
  std::error_code ec;
  if (!t.file_.header.scene.empty() && std::filesystem::exists(scene, ec))
    t.spec_ = loadScene(scene.string());
  // The sim source loops over the scene's frames even when the truth file was cut short.
  t.period_ = static_cast<int>(t.file_.frames.size());
  if (t.spec_ && t.spec_->frames > t.period_) t.period_ = t.spec_->frames;
  return t;
}

LoopTruth LoopTruth::load(const std::string& path) {
  std::string text, why;
  constexpr std::size_t kMaxBytes = 256u << 20;
  if (!platform::readTextFile(path, &text, &why, kMaxBytes)) throw ToolError(why);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') return fromTruthFile(path);
  return fromScene(path);
}

int LoopTruth::sceneFrame(std::int64_t frame_seq, int loop_frames) const {
  const std::int64_t period = loop_frames > 0 ? loop_frames : period_;
  if (frame_seq < 0) return -1;
  const std::int64_t k = frame_seq % period;
  return k < truthFrames() ? static_cast<int>(k) : -1;
}

int LoopTruth::chooseTarget(const std::string& name) const {
  const TruthHeader& h = file_.header;
  if (name.empty()) {
    if (h.targets.size() == 1) return 0;
    std::string names;
    for (const TruthTargetFiles& tf : h.targets) names += (names.empty() ? "" : ", ") + tf.name;
    throw UsageError("the scene has several targets (" + names + "): choose one with --target");
  }
  const int index = file_.targetIndex(name);
  if (index < 0) throw ToolError(path_ + ": the scene has no target '" + name + "'");
  return index;
}

std::pair<std::string, std::string> LoopTruth::inputFiles(int target, const std::string& folder) const {
  const auto t = static_cast<std::size_t>(target);
  if (!from_scene_) {
    const std::filesystem::path base = file_.folder.empty() ? "." : file_.folder;
    return {(base / file_.header.camera).string(), (base / file_.header.targets[t].map).string()};
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw ToolError(folder + ": cannot create the folder: " + ec.message());
  const std::filesystem::path camera = std::filesystem::path(folder) / "camera.yaml";
  const std::filesystem::path map = std::filesystem::path(folder) / file_.header.targets[t].map;
  writeText(camera, cameraFileText(spec_->camera.pipeline_camera));
  writeText(map, targetMapText(spec_->targets[t]));
  return {camera.string(), map.string()};
}

}  // namespace fidpose::tools
