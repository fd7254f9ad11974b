// SPDX-License-Identifier: Apache-2.0
#pragma once

// `fidpose bench --node`: the onboard program's end-to-end latency (frame ready to pose published, p50 and
// p99), sustained frames per second and CPU time per frame at 640x480, 1280x960 and 2208x1242, with the
// sim backend replaying frames rendered at start (so rendering is not timed), the whole node pinned to one
// core and run flat out; once with region-of-interest tracking (the default) and once with full-frame
// search forced. In the same run and on the same frames (rendered again here with the core renderer),
// single-threaded on the same core: OpenCV's cv::aruco::detectMarkers + cv::solvePnP of the board, and
// AprilTag 3 + cv::solvePnP on the tag36h11 twin of the scene (AprilTag cannot read DICT_6X6_250).

#include <cstdint>
#include <string>
#include <vector>

#include "tools/bench/bench_report.hpp"

namespace fidpose::tools {

/// What to run.
struct NodeBenchOptions {
  std::string node_binary;    ///< fidpose-node; "" = next to this program's build tree, else PATH
  int frames = 3000;          ///< frames the node processes per run (--frames of fidpose-node)
  std::string out_dir;        ///< scenes, configs, node logs and node_bench.md go here (created)
  int cpu = 0;                ///< the one core everything timed runs on
  int prerender_frames = 60;  ///< frames of the scene the sim source renders at start and replays
};

/// The node's search mode in a run.
/// How a node run is driven: flat out with region-of-interest tracking or with full-frame search, or
/// tracking with the sim camera paced at the latency target's rate (so latency is not queueing).
enum class NodeSearchMode : std::uint8_t { kTracking, kFullFrame, kTrackingPaced };

/// "tracking", "full-frame" or "tracking, paced 200 Hz".
const char* nodeSearchModeName(NodeSearchMode mode);

/// One run of fidpose-node, from its summary line.
struct NodeRunRow {
  int width = 0;
  int height = 0;
  NodeSearchMode mode = NodeSearchMode::kTracking;
  bool ran = false;               ///< the node ran and printed its summary
  std::string note;               ///< why it did not run, or how the mode was forced; empty when none
  std::uint64_t frames = 0;       ///< frames processed
  std::uint64_t drops = 0;        ///< frames dropped (ring evictions and frames the source lost)
  double fps = 0.0;               ///< processed frames per second over the run
  double latency_p50_us = 0.0;    ///< frame ready to pose published, microseconds
  double latency_p99_us = 0.0;    ///< likewise, 99th percentile
  double cpu_us_per_frame = 0.0;  ///< CPU time of the processing thread per frame, microseconds
  double wall_s = 0.0;            ///< wall time of the whole process (start-up and prerendering included)
};

/// One baseline at one resolution: per-frame detect + solvePnP on the prerendered frames.
struct BaselineRow {
  int width = 0;
  int height = 0;
  std::string method;              ///< e.g. "opencv-default+iterative", "apriltag3-dec2+iterative"
  std::string frames_from;         ///< "same frames" or "tag36h11 twin"
  int frames = 0;                  ///< distinct frames
  int samples = 0;                 ///< timed calls (frames x passes)
  double markers_per_frame = 0.0;  ///< mean markers the detector found
  double poses_fraction = 0.0;     ///< frames that gave a pose
  double p50_us = 0.0;             ///< detect + solvePnP wall time per frame, microseconds
  double p99_us = 0.0;
  double cpu_us_per_frame = 0.0;  ///< thread CPU time per frame, microseconds
  double fps = 0.0;               ///< 1e6 / mean wall time per frame
};

/// Everything the benchmark measured.
struct NodeBenchResult {
  std::string node_binary;
  int frames = 0;  ///< asked per node run
  int cpu = 0;
  int prerender_frames = 0;
  std::vector<NodeRunRow> runs;        ///< per resolution: tracking, then full-frame
  std::vector<BaselineRow> baselines;  ///< per resolution, in the same order
  std::vector<std::string> notes;      ///< caveats worth reading next to the numbers
  std::vector<BenchTarget> targets;    ///< the issue's targets at 1280x960
  std::string load_before;             ///< /proc/loadavg (1, 5, 15 min) at the start of the run
  std::string load_after;              ///< and at its end
};

/// Runs the benchmark; progress lines go to stderr. Throws ToolError when the node binary cannot be found,
/// the output folder or a file in it cannot be written, or a scene cannot be rendered. A node run that
/// fails is a row with its reason, not an error.
NodeBenchResult runNodeBench(const NodeBenchOptions& options);

/// The table (Markdown, also fine on a terminal), the notes and the targets ("holds" / "FAILS").
std::string nodeBenchText(const NodeBenchResult& result);

}  // namespace fidpose::tools
