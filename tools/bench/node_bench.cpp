// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/node_bench.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "tools/bench/node_bench_baselines.hpp"
#include "tools/bench/node_bench_process.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"

namespace fidpose::tools {

namespace {

constexpr double kPi = std::numbers::pi;

/// The resolutions of the issue; the focal length scales with the width (1000 px at 1280).
struct Resolution {
  int width;
  int height;
};
constexpr Resolution kResolutions[] = {{640, 480}, {1280, 960}, {2208, 1242}};
constexpr int kTargetWidth = 1280;
constexpr int kTargetHeight = 960;
constexpr double kTargetP99Us = 5000.0;
constexpr double kTargetTrackingFps = 200.0;
constexpr double kTargetFullFrameFps = 100.0;

/// Baseline passes over the prerendered frames (more samples for their p99).
constexpr int kBaselinePasses = 3;
/// A node run is killed when slower than this many frames per second (plus the start-up allowance).
constexpr double kSlowestFps = 20.0;
constexpr double kStartupAllowanceS = 90.0;

/// Ways to force the node's full-frame search, tried in order with --check-config: a switch of its own,
/// else an ROI margin so wide that the predicted region covers the whole image (the tracker then searches
/// the full frame).
struct FullFrameSwitch {
  const char* tracking_keys;
  const char* note;
};
constexpr FullFrameSwitch kFullFrameSwitches[] = {
    {"roi: false", ""},
    {"roi_margin_px: 4096", "forced by tracking.roi_margin_px 4096 (the node has no tracking.roi switch)"},
};

/// The first three fields of /proc/loadavg (load averages over 1, 5 and 15 minutes).
std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  if (!(in >> a >> b >> c)) return "unknown";
  return a + " " + b + " " + c;
}

std::string resolutionName(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  writeFileAtomically(path, text);
}

/// A 3 x 4 board of 80 mm markers (12 markers, ids 0..11) moving slowly on a closed loop: one lap of a
/// 30 mm circle with a few degrees of tilt and yaw over `frames` frames at 30 Hz, so that replaying the
/// frames in a loop keeps the motion smooth and tracking holds.
std::string sceneText(int width, int height, const char* dictionary, int frames, double fps = 30.0) {
  const double fx = 1000.0 * width / 1280.0;
  std::ostringstream s;
  s << "# Written by `fidpose bench --node`: the node benchmark's board at " << resolutionName(width, height)
    << ".\n";
  s << "fidpose_scene: 1\nname: node-bench-" << resolutionName(width, height) << "\nseed: 5\n";
  s << "camera:\n  resolution: [" << width << ", " << height << "]\n  fx: " << fx
    << "\n  frame_rate_hz: " << fps << "\n  supersample: 1\n"
    << "  sensor: {black_level: 25, white_level: 225, blur_sigma_px: 0.6, read_noise_dn: 2.0}\n";
  s << "background: {kind: gradient, reflectance: 0.35, slope_per_px: " << 0.00015 * 1280.0 / width
    << ", angle_deg: 30}\n";
  s << "targets:\n  - name: board\n    kind: board\n"
    << "    grid: {rows: 3, cols: 4, side_m: 0.08, gap_m: 0.016, dictionary: " << dictionary
    << ", first_id: 0}\n";
  s << "    trajectory:\n      kind: poses\n      frames_per_pose: 1\n      poses:\n";
  char line[200];
  for (int k = 0; k < frames; ++k) {
    const double a = 2.0 * kPi * k / frames;
    std::snprintf(line, sizeof line, "        - {t_m: [%.6f, %.6f, %.6f], rpy_deg: [%.4f, %.4f, %.4f]}\n",
                  0.03 * std::cos(a), 0.02 * std::sin(a), 0.9 + 0.03 * std::sin(a), 180.0 + 4.0 * std::sin(a),
                  3.0 * std::cos(a), 5.0 * std::sin(a));
    s << line;
  }
  return s.str();
}

std::string nodeConfigText(const std::string& scene_path, const std::string& store_path, int prerender_frames,
                           const char* tracking_extra, bool paced = false) {
  std::ostringstream s;
  s << "# Written by `fidpose bench --node`.\n";
  s << "camera:\n  backend: sim\n  sim: {scene: \"" << scene_path
    << "\", paced: " << (paced ? "true" : "false") << ", loop: true, prerender_frames: " << prerender_frames
    << ", buffers: 4}\n";
  s << "detector: {dictionaries: [DICT_6X6_250], max_markers: 64}\n";
  s << "map: {store: \"" << store_path << "\", store_provision: auto, key: \"\"}\n";
  s << "lcm: {url: \"udpm://239.255.76.67:7667?ttl=0\", prefix: \"BENCH\"}\n";
  s << "tracking: {window_frames: 8" << (tracking_extra[0] != '\0' ? ", " : "") << tracking_extra << "}\n";
  s << "pipeline: {ring_frames: 2}\n";
  return s.str();
}

/// The last non-empty line of a process's output (its error, usually).
std::string lastLine(const std::string& output) {
  std::istringstream lines(output);
  std::string line, last;
  while (std::getline(lines, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? "no output" : last;
}

NodeRunRow runNode(const std::string& binary, const std::filesystem::path& config, int width, int height,
                   NodeSearchMode mode, const NodeBenchOptions& options) {
  NodeRunRow row;
  row.width = width;
  row.height = height;
  row.mode = mode;
  const std::filesystem::path log = std::filesystem::path(config).replace_extension(".log");
  const double timeout_s = kStartupAllowanceS + options.frames / kSlowestFps;
  const ProcessOutcome run =
      runPinnedProcess(binary, {"--config", config.string(), "--frames", std::to_string(options.frames)},
                       options.cpu, log.string(), timeout_s);
  row.wall_s = run.wall_s;
  const std::optional<NodeSummary> summary = parseNodeSummary(run.output);
  if (!run.started || run.timed_out || run.exit_code != 0 || !summary) {
    if (run.timed_out) {
      row.note = "killed after " + std::to_string(static_cast<int>(timeout_s)) + " s";
    } else if (run.signal != 0) {
      row.note = "ended by signal " + std::to_string(run.signal);
    } else if (!summary && run.exit_code == 0) {
      row.note = "no summary line";
    } else {
      row.note = "exit " + std::to_string(run.exit_code);
    }
    row.note += ": " + lastLine(run.output) + " (log " + log.string() + ")";
    return row;
  }
  row.ran = true;
  row.frames = summary->frames;
  row.drops = summary->drops;
  row.fps = summary->fps;
  row.latency_p50_us = summary->latency_p50_us;
  row.latency_p99_us = summary->latency_p99_us;
  row.cpu_us_per_frame = summary->cpu_us_per_frame;
  return row;
}

/// The full-frame config of a resolution: the first switch the node accepts, or the reason none is.
bool writeFullFrameConfig(const std::string& binary, const std::filesystem::path& config,
                          const std::string& scene, const std::string& store, const NodeBenchOptions& options,
                          std::string* note) {
  std::string refused;
  for (const FullFrameSwitch& sw : kFullFrameSwitches) {
    writeText(config, nodeConfigText(scene, store, options.prerender_frames, sw.tracking_keys));
    const std::filesystem::path log = std::filesystem::path(config).replace_extension(".check.log");
    const ProcessOutcome check = runPinnedProcess(binary, {"--config", config.string(), "--check-config"},
                                                  options.cpu, log.string(), 30.0);
    if (check.started && check.exit_code == 0) {
      *note = sw.note;
      return true;
    }
    refused += std::string(refused.empty() ? "" : "; ") + "tracking {" + sw.tracking_keys +
               "} refused: " + lastLine(check.output);
  }
  *note = "no way to force full-frame search: " + refused;
  return false;
}

BenchTarget target(const std::string& what, const NodeRunRow* row, double measured, double limit,
                   bool at_most) {
  BenchTarget t;
  t.what = what;
  t.limit = limit;
  t.measured = row != nullptr && row->ran ? measured : std::numeric_limits<double>::quiet_NaN();
  t.holds = row != nullptr && row->ran && (at_most ? measured <= limit : measured >= limit);
  return t;
}

const NodeRunRow* findRun(const NodeBenchResult& result, int width, int height, NodeSearchMode mode) {
  for (const NodeRunRow& r : result.runs) {
    if (r.width == width && r.height == height && r.mode == mode) return &r;
  }
  return nullptr;
}

}  // namespace

const char* nodeSearchModeName(NodeSearchMode mode) {
  switch (mode) {
    case NodeSearchMode::kTracking: return "tracking";
    case NodeSearchMode::kFullFrame: return "full-frame";
    case NodeSearchMode::kTrackingPaced: return "tracking, paced 200 Hz";
  }
  return "unknown";
}

NodeBenchResult runNodeBench(const NodeBenchOptions& options) {
  NodeBenchResult result;
  result.node_binary = findNodeBinary(options.node_binary);
  result.frames = options.frames;
  result.cpu = options.cpu;
  result.prerender_frames = options.prerender_frames;
  result.load_before = loadAverage();
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(options.out_dir, ec);
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw ToolError(options.out_dir + ": cannot create the folder");

  for (const Resolution& res : kResolutions) {
    const std::string name = resolutionName(res.width, res.height);
    const std::filesystem::path scene = dir / ("scene_" + name + ".yaml");
    const std::filesystem::path twin = dir / ("scene_" + name + "_tag36h11.yaml");
    writeText(scene, sceneText(res.width, res.height, "DICT_6X6_250", options.prerender_frames));
    writeText(twin, sceneText(res.width, res.height, "DICT_APRILTAG_36h11", options.prerender_frames));
    const std::string store = (dir / ("map_" + name + ".store")).string();

    const std::filesystem::path tracking_config = dir / ("node_" + name + "_tracking.yaml");
    writeText(tracking_config, nodeConfigText(scene.string(), store, options.prerender_frames, ""));
    std::fprintf(stderr, "bench --node: %s, tracking, %d frames on core %d...\n", name.c_str(),
                 options.frames, options.cpu);
    result.runs.push_back(runNode(result.node_binary, tracking_config, res.width, res.height,
                                  NodeSearchMode::kTracking, options));

    // The latency target is for a camera at 200 Hz: frames handed out at that rate, so latency is the
    // node's own and not time spent queued behind earlier frames as in the flat-out run.
    const std::filesystem::path paced_scene = dir / ("scene_" + name + "_200hz.yaml");
    writeText(paced_scene,
              sceneText(res.width, res.height, "DICT_6X6_250", options.prerender_frames, kTargetTrackingFps));
    const std::filesystem::path paced_config = dir / ("node_" + name + "_tracking_200hz.yaml");
    writeText(paced_config, nodeConfigText(paced_scene.string(), store, options.prerender_frames, "", true));
    std::fprintf(stderr, "bench --node: %s, tracking paced at 200 Hz, %d frames on core %d...\n",
                 name.c_str(), options.frames, options.cpu);
    result.runs.push_back(runNode(result.node_binary, paced_config, res.width, res.height,
                                  NodeSearchMode::kTrackingPaced, options));

    const std::filesystem::path full_config = dir / ("node_" + name + "_full_frame.yaml");
    std::string note;
    if (writeFullFrameConfig(result.node_binary, full_config, scene.string(), store, options, &note)) {
      std::fprintf(stderr, "bench --node: %s, full-frame search, %d frames on core %d...\n", name.c_str(),
                   options.frames, options.cpu);
      result.runs.push_back(runNode(result.node_binary, full_config, res.width, res.height,
                                    NodeSearchMode::kFullFrame, options));
      if (!note.empty()) {
        result.runs.back().note =
            note + (result.runs.back().note.empty() ? "" : "; ") + result.runs.back().note;
      }
    } else {
      NodeRunRow row;
      row.width = res.width;
      row.height = res.height;
      row.mode = NodeSearchMode::kFullFrame;
      row.note = note;
      result.runs.push_back(row);
    }

    std::fprintf(stderr, "bench --node: %s, baselines on the same %d frames, core %d...\n", name.c_str(),
                 options.prerender_frames, options.cpu);
    const ThreadPin pin(options.cpu);
    if (!pin.ok())
      result.notes.push_back("baselines at " + name + ": could not pin to core " +
                             std::to_string(options.cpu));
    const std::vector<BaselineRow> rows =
        runNodeBaselines(scene.string(), twin.string(), options.prerender_frames, kBaselinePasses);
    result.baselines.insert(result.baselines.end(), rows.begin(), rows.end());
  }

  result.load_after = loadAverage();
  const NodeRunRow* tracking = findRun(result, kTargetWidth, kTargetHeight, NodeSearchMode::kTracking);
  const NodeRunRow* full = findRun(result, kTargetWidth, kTargetHeight, NodeSearchMode::kFullFrame);
  const NodeRunRow* paced = findRun(result, kTargetWidth, kTargetHeight, NodeSearchMode::kTrackingPaced);
  result.targets.push_back(target("1280x960 tracking at 200 Hz: latency p99 <= 5 ms (us)", paced,
                                  paced != nullptr ? paced->latency_p99_us : 0.0, kTargetP99Us, true));
  result.targets.push_back(target("1280x960 tracking: sustained fps >= 200", tracking,
                                  tracking != nullptr ? tracking->fps : 0.0, kTargetTrackingFps, false));
  result.targets.push_back(target("1280x960 full-frame search: sustained fps >= 100", full,
                                  full != nullptr ? full->fps : 0.0, kTargetFullFrameFps, false));

  result.notes.push_back("node: the whole process (capture, processing and LCM threads) pinned to core " +
                         std::to_string(options.cpu) + ", sim backend unpaced, " +
                         std::to_string(options.prerender_frames) +
                         " frames prerendered at start and replayed in a loop; latency and CPU per frame as "
                         "the node's summary line reports them (CPU: its processing thread)");
  result.notes.push_back(
      "baselines: single-threaded on core " + std::to_string(options.cpu) + ", the " +
      std::to_string(options.prerender_frames) +
      " frames rendered again here (realisation 0, as "
      "the sim source does), each timed up to " +
      std::to_string(kBaselinePasses) +
      " times (a method stops after the pass that spends 10 s: column calls); time = detect + solvePnP of "
      "the board's detected corners; AprilTag 3 reads no "
      "DICT_6X6_250 code, so it runs on the same scene with tag36h11 markers (same board, poses, "
      "lighting and noise)");
  result.notes.push_back(
      "ratios: a baseline's p50 / the node's p50 latency with tracking (x trk) and with full-frame search "
      "(x full), and a baseline's CPU per frame / the node's (cpu x trk, cpu x full); above 1 the node is "
      "faster. The node's latency includes the wait in its frame ring, which stays full when it runs flat "
      "out");
  result.notes.push_back("load average (1, 5, 15 min) at the start " + result.load_before + ", at the end " +
                         result.load_after +
                         ": on a busy machine the wall times (fps, p50, p99) include other "
                         "programs' use of core " +
                         std::to_string(options.cpu) + "; CPU per frame does not");
  return result;
}

}  // namespace fidpose::tools
