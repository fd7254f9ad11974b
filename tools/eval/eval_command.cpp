// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/eval_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "platform/lcm/channels.hpp"
#include "tools/common/cli/args.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/evaluation/eval_frames.hpp"
#include "tools/common/evaluation/lcm_log_poses.hpp"
#include "tools/common/io/map_file.hpp"
#include "tools/common/io/pose_log.hpp"
#include "tools/common/pipeline/monte_carlo.hpp"
#include "tools/common/pipeline/scene_output.hpp"
#include "tools/eval/eval_report.hpp"

namespace fidpose::tools {
namespace {

constexpr const char* kUsage =
    R"(usage: fidpose eval --truth TRUTH --poses POSES --out DIR [--target NAME]
                   [--monte-carlo N] [--mc-frames K | --mc-frame I[,J...]] [--jobs N]
       fidpose eval --lcm-log LOG (--scene SCENE | --truth TRUTH) --out DIR [--prefix P]
                   [--loop-frames N] [--target NAME] [--monte-carlo N] ...

Compares the pipeline's poses of a rendered sequence with its ground truth and writes a metrology report
(DIR/report.md with plots in DIR/plots/*.svg, and CSV tables): errors per axis (position mm, Z-Y-X
rotation deg, total angle), the pipeline's propagated uncertainty, NEES and 95 % coverage, ISO 9283 pose
accuracy and repeatability where poses repeat, the run-to-run repeatability, the influencing parameters
of each frame and their correlation table, and a Monte Carlo of chosen frames.

  --truth TRUTH     truth.jsonl written by 'fidpose sim' (the scene, calibration and maps next to it)
  --poses POSES     the pipeline's output: the JSON lines of
                    'fidpose detect FRAMES --camera camera.yaml --map <target>.map.yaml --json'
  --out DIR         the report's folder (created)
  --lcm-log LOG     instead of --poses: an LCM log recorded with lcm-logger from a node running the sim
                    camera; its pose_t messages on the pose channel are compared with the truth of
                    scene frame frame_seq mod (frames of the scene), so looped passes count apart
  --scene SCENE     with --lcm-log: the scene file the node rendered (its camera and map are written
                    into DIR); or give --truth, the truth.jsonl of 'fidpose sim' on that scene
  --prefix P        with --lcm-log: the node's channel prefix (default none: FIDPOSE_POSE)
  --loop-frames N   with --lcm-log: the period of frame_seq when the node replays N prerendered frames
  --target NAME     the target the poses are of (default: the scene's only target)
  --monte-carlo N   noise realisations per Monte Carlo frame, each rendered and run through the
                    detector and the pose (default 200; 0: no Monte Carlo; at most 100000)
  --mc-frames K     how many frames, spread evenly over the sequence (default 3)
  --mc-frame LIST   exactly these frames (comma-separated frame numbers)
  --jobs N          threads of the Monte Carlo (default: the number of cores; at most 256). Each job
                    holds its own renderer, image and detector: per pixel of the scene's resolution
                    about 28 bytes at supersample 1, 20 K^2 + 4 K + 8 at supersample K (4 K^2 more with
                    motion blur), plus 9 for the image and the detector; 1280x960 at supersample 4
                    with motion blur is ~0.5 GB per job. The estimate for the scene is printed, and
                    N jobs needing more than the machine's physical memory are refused
)";

std::vector<int> parseFrameList(const std::string& text, int frames) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    std::size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || v < 0 || v >= frames) {
      throw UsageError("--mc-frame: '" + item + "' is not a frame number of the sequence (0.." +
                       std::to_string(frames - 1) + ")");
    }
    out.push_back(v);
    start = end + 1;
  }
  return out;
}

std::vector<int> spreadFrames(int count, int frames) {
  std::vector<int> out;
  if (count <= 0 || frames <= 0) return out;
  if (count >= frames) count = frames;
  for (int i = 0; i < count; ++i) {
    const int f =
        count == 1 ? frames / 2 : static_cast<int>(static_cast<long long>(i) * (frames - 1) / (count - 1));
    if (out.empty() || out.back() != f) out.push_back(f);
  }
  return out;
}

// The Monte Carlo of the chosen frames (when `realisations` > 0), the report and the summary on stdout.
int finishReport(const ParsedArgs& parsed, EvalReportInput* in, const TruthHeader& header,
                 const SceneSpec& spec, const std::string& scene_path, int target,
                 const std::string& camera_path, const std::string& map_path, int realisations, int jobs) {
  EvalReportInput& input = *in;
  if (const std::string flagged = flaggedCovarianceLine(input.frames); !flagged.empty())
    std::fprintf(stderr, "fidpose eval: warning: %s\n", flagged.c_str());
  if (realisations > 0) {
    if (spec.name != header.scene_name || spec.camera.camera.width != header.width ||
        spec.camera.camera.height != header.height || spec.frames < header.frames ||
        spec.seed != header.seed) {
      throw ToolError(scene_path +
                      ": the scene does not match the truth file (name, size, seed or frames differ)");
    }
    checkMonteCarloMemory(spec, jobs, realisations, "--jobs");
    const int threads = std::max(1, std::min(jobs, realisations));
    std::fprintf(stderr, "fidpose eval: Monte Carlo: %d job(s) of ~%zu MB each (%dx%d, supersample %d)\n",
                 threads, (monteCarloJobBytes(spec) + (1u << 20) - 1) >> 20, spec.camera.camera.width,
                 spec.camera.camera.height, spec.camera.supersample);
    std::vector<int> mc_frames;
    if (auto list = parsed.value("mc-frame")) {
      mc_frames = parseFrameList(*list, header.frames);
    } else {
      int count = 3;
      if (auto k = parsed.positiveInt("mc-frames")) count = *k;
      mc_frames = spreadFrames(count, header.frames);
    }
    for (int f : mc_frames) {
      std::fprintf(stderr, "fidpose eval: Monte Carlo of frame %d: %d realisations...\n", f, realisations);
      input.monte_carlo.push_back(
          monteCarloFrame(spec, target, camera_path, map_path, f, realisations, jobs));
    }
  }
  const std::string report = writeEvalReport(input, *parsed.value("out"));
  std::fputs(evalSummaryText(input, report).c_str(), stdout);
  return 0;
}

// `fidpose eval --lcm-log`: the node's poses from an LCM log against the truth of the scene it rendered.
int runLcmLog(const ParsedArgs& parsed, int realisations, int jobs) {
  const std::string log_path = *parsed.value("lcm-log");
  const std::string truth_path = parsed.has("scene") ? *parsed.value("scene") : *parsed.value("truth");
  const LoopTruth truth =
      parsed.has("scene") ? LoopTruth::fromScene(truth_path) : LoopTruth::fromTruthFile(truth_path);
  platform::ChannelNames channels;
  const std::string prefix = parsed.value("prefix").value_or("");
  if (const Status s = platform::makeChannelNames(prefix, &channels); !s.ok()) {
    throw UsageError("--prefix '" + prefix + "': " + (s.detail ? s.detail : "not a channel prefix"));
  }
  int loop_frames = 0;
  if (auto n = parsed.positiveInt("loop-frames")) loop_frames = *n;
  const int target = truth.chooseTarget(parsed.value("target").value_or(""));
  const std::string out_dir = *parsed.value("out");
  const auto [camera_path, map_path] =
      truth.inputFiles(target, (std::filesystem::path(out_dir) / "inputs").string());
  MarkerMap map;
  loadMarkerMapFile(map_path, &map);

  std::string log_warning;
  const std::vector<NodePose> poses = readNodePoses(log_path, channels.pose, &log_warning);
  if (!log_warning.empty()) std::fprintf(stderr, "fidpose eval: %s\n", log_warning.c_str());
  const PairedPoses paired = pairWithTruth(poses, truth, loop_frames);
  if (paired.skipped > 0) {
    std::fprintf(stderr, "fidpose eval: %d pose(s) of frames past the truth left out\n", paired.skipped);
  }
  if (paired.log.empty()) throw ToolError(log_path + ": no pose of the log has a frame in the truth");
  EvalReportInput input;
  input.scene_name = truth.file().header.scene_name;
  input.target_name = truth.file().header.targets[static_cast<std::size_t>(target)].name;
  input.truth_path = truth_path;
  input.log_path = log_path;
  input.frames = evaluateNodePoses(paired, target, map, log_path);
  input.summary = summarise(input.frames);
  input.repeatability = repeatability(input.frames);
  if (realisations > 0 && !truth.scene()) {
    throw ToolError(truth_path +
                    ": the scene file next to the truth is missing (needed by the Monte Carlo; "
                    "or give --monte-carlo 0)");
  }
  return finishReport(parsed, &input, truth.file().header, realisations > 0 ? *truth.scene() : SceneSpec{},
                      truth_path, target, camera_path, map_path, realisations, jobs);
}

int run(const std::vector<std::string>& args) {
  const ParsedArgs parsed(args, {{"truth", true},
                                 {"poses", true},
                                 {"out", true},
                                 {"target", true},
                                 {"monte-carlo", true},
                                 {"mc-frames", true},
                                 {"mc-frame", true},
                                 {"jobs", true},
                                 {"lcm-log", true},
                                 {"scene", true},
                                 {"prefix", true},
                                 {"loop-frames", true},
                                 {"help", false}});
  if (parsed.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!parsed.positional().empty()) throw UsageError("unexpected argument '" + parsed.positional()[0] + "'");
  const bool lcm_log = parsed.has("lcm-log");
  if (lcm_log) {
    if (parsed.has("poses")) throw UsageError("give --poses or --lcm-log, not both");
    if (parsed.has("scene") == parsed.has("truth"))
      throw UsageError("--lcm-log needs one of --scene and --truth");
    if (!parsed.value("out")) throw UsageError("--out is required");
  } else {
    for (const char* lcm_only : {"scene", "prefix", "loop-frames"}) {
      if (parsed.has(lcm_only)) throw UsageError(std::string("--") + lcm_only + " goes with --lcm-log");
    }
    for (const char* required : {"truth", "poses", "out"}) {
      if (!parsed.value(required)) throw UsageError(std::string("--") + required + " is required");
    }
  }
  int realisations = 200;
  if (auto v = parsed.value("monte-carlo")) {
    try {
      std::size_t used = 0;
      realisations = std::stoi(*v, &used);
      if (used != v->size() || realisations < 0) throw std::invalid_argument("n");
    } catch (const std::exception&) {
      throw UsageError("--monte-carlo: '" + *v + "' is not a count >= 0 (at most " +
                       std::to_string(kMaxMonteCarloRealisations) + ")");
    }
    if (realisations > kMaxMonteCarloRealisations) {
      throw UsageError("--monte-carlo: " + *v + " realisations is more than the limit of " +
                       std::to_string(kMaxMonteCarloRealisations));
    }
  }
  int jobs =
      std::min(kMaxMonteCarloJobs, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  if (auto n = parsed.positiveInt("jobs")) {
    if (*n > kMaxMonteCarloJobs) {
      throw UsageError("--jobs: " + std::to_string(*n) + " is more than the limit of " +
                       std::to_string(kMaxMonteCarloJobs) + " Monte Carlo threads");
    }
    jobs = *n;
  }

  if (lcm_log) return runLcmLog(parsed, realisations, jobs);
  const std::string truth_path = *parsed.value("truth");
  const std::string poses_path = *parsed.value("poses");
  const TruthFile truth = TruthFile::load(truth_path);
  std::string target_name;
  if (auto t = parsed.value("target")) {
    target_name = *t;
  } else if (truth.header.targets.size() == 1) {
    target_name = truth.header.targets[0].name;
  } else {
    std::string names;
    for (const TruthTargetFiles& tf : truth.header.targets) names += (names.empty() ? "" : ", ") + tf.name;
    throw UsageError("the scene has several targets (" + names + "): choose one with --target");
  }
  const int target = truth.targetIndex(target_name);
  if (target < 0) throw ToolError(truth_path + ": the scene has no target '" + target_name + "'");
  const std::filesystem::path folder = truth.folder.empty() ? "." : truth.folder;
  const std::string map_path = (folder / truth.header.targets[static_cast<std::size_t>(target)].map).string();
  const std::string camera_path = (folder / truth.header.camera).string();
  MarkerMap map;
  loadMarkerMapFile(map_path, &map);

  const std::vector<LoggedFrame> log = readDetectLog(poses_path);
  for (const std::string& note : checkSameSequence(truth, truth_path, log, poses_path))
    std::fprintf(stderr, "fidpose eval: %s\n", note.c_str());
  EvalReportInput input;
  input.scene_name = truth.header.scene_name;
  input.target_name = target_name;
  input.truth_path = truth_path;
  input.log_path = poses_path;
  input.frames = evaluateFrames(truth, target, map, log, poses_path);
  input.summary = summarise(input.frames);
  input.repeatability = repeatability(input.frames);

  const std::string scene_path = (folder / truth.header.scene).string();
  return finishReport(parsed, &input, truth.header, realisations > 0 ? loadScene(scene_path) : SceneSpec{},
                      scene_path, target, camera_path, map_path, realisations, jobs);
}

}  // namespace

const Subcommand& evalSubcommand() {
  static const Subcommand command{"eval", "metrology report of a pipeline's poses against a rendered truth",
                                  kUsage, run};
  return command;
}

}  // namespace fidpose::tools
