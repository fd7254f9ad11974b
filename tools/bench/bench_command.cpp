// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/bench_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "sim/rng.hpp"
#include "tools/bench/bench_detector.hpp"
#include "tools/bench/bench_report.hpp"
#include "tools/bench/chain_bench.hpp"
#include "tools/bench/mc_bench.hpp"
#include "tools/bench/node_bench.hpp"
#include "tools/bench/p3p_bench.hpp"
#include "tools/bench/pose_bench.hpp"
#include "tools/common/cli/args.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"
#include "tools/common/pipeline/synthetic_frames.hpp"

namespace fidpose::tools {

namespace {

constexpr const char* kUsage = R"(usage: fidpose bench [--json] [--frames N] [--quick] [--pose] [--problems N]
       fidpose bench --p3p [--solves N] [--json]
       fidpose bench --monte-carlo [--scene FILE] [--frame K] [--realisations N] [--target NAME] [--json]
       fidpose bench --node [--node-binary PATH] [--frames N] [--out DIR]
       fidpose bench --chains [--poses N] [--realisations N] [--only TEXT] [--jobs N] [--json]

Renders the same frames for every detector (DICT_APRILTAG_36h11 markers, noise sigma 2 grey levels,
blur sigma 0.6 px, fixed seeds) at 640x480, 1280x960 and 2208x1242 with 1, 12 and 40 markers, and runs,
single-threaded and in this one run: fidpose; OpenCV's cv::aruco::detectMarkers with corner refinement
NONE (the default), SUBPIX and APRILTAG; AprilTag 3 with quad_decimate 1 and 2 (refine_edges on).
Per detector and case: median ms per frame, recall, false positives, corner RMS and largest corner error
(px) against the renderer's truth, and how many times faster fidpose is ("fidpose x" = the detector's
median time / fidpose's). Then the issue's targets at 1280x960 with 12 markers, each "holds" or "FAILS".

Then, in the same run, the P3P section: fidpose's P3P (Lambda Twist) against OpenCV's cv::solveP3P
(P3P, AP3P) on the same noiseless problems: nanoseconds per solve, the ratio to fidpose's, poses per
solve and how often the truth is among them. Then the pose section: P3P nanoseconds per solve; and on
synthetic problems with known truth and corner noise (sigma 0.1-0.3 px per marker; a 3x4 board of 50 mm
markers = 48 corners at 0.5-2 m, and a single 50 mm marker at 0.3-1 m) fidpose's full target pose (RANSAC + LM + covariance) and
single-marker pose against OpenCV's cv::solvePnP (ITERATIVE, SQPNP, IPPE_SQUARE for the single marker)
and cv::solvePnPRansac on the same corners: median time, translation (mm) and rotation (deg) errors,
fidpose's ratios, NEES of its covariance, and the pose targets (P3P <= 0.5 us, full pose <= 50 us, errors
no worse than the best OpenCV method, a covariance where OpenCV has none).

  --frames N   frames per case (default 10)
  --quick      3 frames per case (unless --frames is given)
  --pose       only the pose section (a few seconds)
  --p3p        only the P3P section
  --solves N   P3P solves per method (default 200000)
  --problems N pose problems per case (default 3000)
  --monte-carlo  only the Monte Carlo section: frame K of a bench scene rendered once, then N sensor-noise
               realisations, and on the same images, single-threaded: fidpose (detector + target pose
               with covariance, as `fidpose detect --camera --map`), cv::aruco::detectMarkers (NONE,
               SUBPIX) + cv::solvePnP (ITERATIVE, SQPNP) on the map's corners, and AprilTag 3 + solvePnP
               when the markers are tag36h11: median ms, RMS pose error per axis, NEES and 95 %
               coverage; then the target: N realisations through `fidpose eval`'s Monte Carlo
               (render + detect + pose, all cores) in <= 5 s
  --scene FILE the scene (default tools/sim/scenes/mockup_rotation.yaml of the source tree)
  --frame K    the frame (default the middle one)
  --realisations N  noise realisations (default 200)
  --target NAME     the target (default the first)
  --node       only the node section: fidpose-node's latency from frame ready to pose published (p50,
               p99), sustained fps and CPU us per frame at 640x480, 1280x960 and 2208x1242, a 12-marker
               board replayed by the sim backend from frames prerendered at start, the whole node pinned
               to core 0 and unpaced, with tracking (region of interest) and with full-frame search; then
               on the same frames, on core 0: cv::aruco::detectMarkers + cv::solvePnP, and AprilTag 3 +
               solvePnP on the board's tag36h11 twin; the table also goes to DIR/node_bench.md
  --node-binary PATH  fidpose-node (default <build>/firmware/node/fidpose-node next to this program,
               else PATH)
  --frames N   with --node: frames per node run (default 3000)
  --out DIR    with --node: scenes, configs, logs and node_bench.md (default ./node-bench)
  --chains     only the imaging-chain section (docs/imaging_chains.md): per imaging condition (PSFs,
               sharpening, denoising, Bayer, JPEG, tone curve, low light, vignetting, distortion, a
               camera's whole processing) and target (a 10 cm marker, a 2 x 3 board), fresh random poses
               formed by an image formation that shares no code with src/sim (tools/common/chain), and on
               the same frames fidpose against cv::aruco::detectMarkers (SUBPIX) + cv::solvePnP with a
               covariance from its reprojection residuals: NEES, 95 % coverage, the reported corner sigma
               against the corner error (z_rms), then the corners by the marker's size in the image
  --poses N    with --chains: random poses per cell (default 60; the docs' table has 150)
  --realisations N  with --chains: noise realisations per pose (default 3)
  --only TEXT  with --chains: only the conditions whose name holds TEXT
  --jobs N     with --chains: cells measured at once (default: the cores)
  --json       JSON lines on stdout (one {"row": ...} per row, then {"targets": [...]}; one
               {"p3p_row": ...} per P3P row; then {"p3p_ns_per_solve"}, one {"pose_row": ...} per pose
               row, {"pose_targets": [...]};
               with --monte-carlo {"mc_frame": ...}, one {"mc_row": ...} per row, {"mc_targets": [...]};
               with --chains one {"chain_row": ...} per cell, {"chain_summary": ...});
               the tables go to stderr
  -h, --help   this text

Detections match the truth by id and nearest centre. AprilTag's corners are converted to OpenCV's
order (AprilTag corner k is OpenCV corner (1-k) mod 4) and pixel convention (-0.5 px); the mean signed
corner offset of each detector is printed under the table. Benchmarks measure this machine at this
moment: they are not tests.
)";

constexpr int kDefaultFrames = 10;
constexpr int kQuickFrames = 3;
constexpr int kDefaultPoseProblems = 3000;
constexpr int kDefaultP3PSolves = 200000;
constexpr std::uint64_t kPoseSeed = 7;

struct BenchCase {
  int width;
  int height;
  int markers;
};

constexpr BenchCase kCases[] = {
    {640, 480, 1},   {640, 480, 12},  {640, 480, 40},   {1280, 960, 1},   {1280, 960, 12},
    {1280, 960, 40}, {2208, 1242, 1}, {2208, 1242, 12}, {2208, 1242, 40},
};

/// The scene of a case: sides from 24 px up to a size at which the asked markers still fit.
SyntheticSpec specFor(const BenchCase& c) {
  SyntheticSpec spec;
  spec.width = c.width;
  spec.height = c.height;
  spec.markers = c.markers;
  spec.dictionary = DictionaryId::DICT_APRILTAG_36h11;
  spec.side_px_min = 24.0;
  spec.side_px_max =
      std::max(48.0, 0.8 * std::min(c.width, c.height) / std::sqrt(static_cast<double>(c.markers)));
  spec.noise_sigma = 2.0;
  spec.blur_sigma_px = 0.6;
  return spec;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

std::vector<std::unique_ptr<BenchDetector>> makeDetectors() {
  std::vector<std::unique_ptr<BenchDetector>> detectors;
  detectors.push_back(makeFidposeBenchDetector());  // first: the others' speed-up refers to it
  detectors.push_back(makeOpenCvBenchDetector(ArucoRefinement::kNone));
  detectors.push_back(makeOpenCvBenchDetector(ArucoRefinement::kSubpix));
  detectors.push_back(makeOpenCvBenchDetector(ArucoRefinement::kAprilTag));
  detectors.push_back(makeAprilTagBenchDetector(1.0F));
  detectors.push_back(makeAprilTagBenchDetector(2.0F));
  return detectors;
}

std::vector<BenchRow> runCase(const BenchCase& c, int frames, SyntheticRenderer& renderer,
                              std::vector<std::unique_ptr<BenchDetector>>& detectors,
                              std::uint64_t case_seed) {
  const SyntheticSpec spec = specFor(c);
  std::vector<SyntheticFrame> rendered;
  for (int f = 0; f < frames; ++f) {
    rendered.push_back(renderer.render(spec, mix64(case_seed * 1000003ULL + static_cast<std::uint64_t>(f))));
  }
  std::vector<BenchRow> rows;
  for (auto& detector : detectors) {
    detector->detect(rendered.front().grey);  // warm-up: first-call allocations and caches, not timed
    std::vector<double> times;
    MatchScore score;
    for (const SyntheticFrame& frame : rendered) {
      const TimedDetections found = detector->detect(frame.grey);
      times.push_back(found.time_ms);
      score += matchToTruth(frame.truth, found.markers);
    }
    BenchRow row;
    row.width = c.width;
    row.height = c.height;
    row.markers_asked = c.markers;
    row.frames = frames;
    row.detector = detector->name();
    row.median_ms = median(times);
    row.recall = score.recall();
    row.truth_markers = score.truth_markers;
    row.false_positives = score.false_positives;
    row.corner_rms_px = score.cornerRmsPx();
    row.max_corner_err_px = score.max_corner_err;
    row.mean_dx_px = score.meanDx();
    row.mean_dy_px = score.meanDy();
    rows.push_back(row);
  }
  for (BenchRow& row : rows) {
    row.fidpose_speedup = rows.front().median_ms > 0.0 ? row.median_ms / rows.front().median_ms : 0.0;
  }
  return rows;
}

std::string offsetNotes(const std::vector<BenchRow>& rows) {
  // Mean signed corner error per detector over all cases, weighted by the truth markers of each row.
  std::string out = "mean signed corner error (detected - truth), px, all cases:\n";
  std::vector<std::string> names;
  for (const BenchRow& r : rows) {
    if (std::find(names.begin(), names.end(), r.detector) == names.end()) names.push_back(r.detector);
  }
  char buf[160];
  for (const std::string& name : names) {
    double sx = 0.0, sy = 0.0, w = 0.0;
    for (const BenchRow& r : rows) {
      if (r.detector != name || r.recall <= 0.0) continue;
      const double weight = r.recall * r.truth_markers;
      sx += weight * r.mean_dx_px;
      sy += weight * r.mean_dy_px;
      w += weight;
    }
    std::snprintf(buf, sizeof buf, "  %-17s dx %+7.4f  dy %+7.4f\n", name.c_str(), w > 0 ? sx / w : 0.0,
                  w > 0 ? sy / w : 0.0);
    out += buf;
  }
  return out;
}

void runDetectorSection(int frames, bool json, std::FILE* table_out);
void runP3PSection(const ParsedArgs& args, bool json, std::FILE* table_out);
int runMonteCarloSection(const ParsedArgs& args, bool json, std::FILE* table_out);
int runNodeSection(const ParsedArgs& args);
int runChainSection(const ParsedArgs& args, bool json, std::FILE* table_out);

int runBench(const std::vector<std::string>& argv) {
  const ParsedArgs args(argv, {{"json", false},
                               {"frames", true},
                               {"quick", false},
                               {"pose", false},
                               {"problems", true},
                               {"p3p", false},
                               {"solves", true},
                               {"monte-carlo", false},
                               {"scene", true},
                               {"frame", true},
                               {"realisations", true},
                               {"target", true},
                               {"node", false},
                               {"node-binary", true},
                               {"out", true},
                               {"chains", false},
                               {"poses", true},
                               {"only", true},
                               {"jobs", true}});
  if (args.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional().front() + "'");
  if (args.has("node")) return runNodeSection(args);
  const int frames = args.positiveInt("frames").value_or(args.has("quick") ? kQuickFrames : kDefaultFrames);
  const bool json = args.has("json");
  std::FILE* table_out = json ? stderr : stdout;

  const int problems = args.positiveInt("problems").value_or(kDefaultPoseProblems);

  cv::setNumThreads(1);  // OpenCV's parallel_for_ would otherwise use every core
  if (args.has("monte-carlo")) return runMonteCarloSection(args, json, table_out);
  if (args.has("chains")) return runChainSection(args, json, table_out);
  if (args.has("p3p")) {
    runP3PSection(args, json, table_out);
    return 0;
  }
  if (!args.has("pose")) {
    runDetectorSection(frames, json, table_out);
    std::fputs("\n", table_out);
    runP3PSection(args, json, table_out);
  }
  std::fprintf(stderr, "bench: pose, %d problems per case...\n", problems);
  const PoseBenchResult pose = runPoseBench(problems, kPoseSeed);
  std::fputs("\n", table_out);
  std::fputs(poseBenchText(pose).c_str(), table_out);
  if (json) std::fputs(poseBenchJson(pose).c_str(), stdout);
  return 0;
}

/// The detector section: every case, the table, the offset notes and the targets.
void runDetectorSection(int frames, bool json, std::FILE* table_out) {
  SyntheticRenderer renderer;
  auto detectors = makeDetectors();
  std::vector<BenchRow> rows;
  std::uint64_t case_seed = 1;
  for (const BenchCase& c : kCases) {
    std::fprintf(stderr, "bench: %dx%d, %d marker%s, %d frames...\n", c.width, c.height, c.markers,
                 c.markers == 1 ? "" : "s", frames);
    const std::vector<BenchRow> case_rows = runCase(c, frames, renderer, detectors, case_seed++);
    rows.insert(rows.end(), case_rows.begin(), case_rows.end());
  }
  const std::vector<BenchTarget> targets = benchTargets(rows);
  std::fputs(benchTable(rows).c_str(), table_out);
  std::fputs("\n", table_out);
  std::fputs(offsetNotes(rows).c_str(), table_out);
  std::fputs("\n", table_out);
  std::fputs(targetsText(targets).c_str(), table_out);
  if (json) std::fputs(benchJson(rows, targets).c_str(), stdout);
}

/// The P3P section (p3p_bench.hpp): the table.
void runP3PSection(const ParsedArgs& args, bool json, std::FILE* table_out) {
  const int solves = args.positiveInt("solves").value_or(kDefaultP3PSolves);
  std::fprintf(stderr, "bench: P3P, %d solves per method...\n", solves);
  const P3PBenchResult result = runP3PBench(solves, kPoseSeed);
  std::fputs(p3pBenchText(result).c_str(), table_out);
  if (json) std::fputs(p3pBenchJson(result).c_str(), stdout);
}

/// The Monte Carlo section (mc_bench.hpp) alone.
int runMonteCarloSection(const ParsedArgs& args, bool json, std::FILE* table_out) {
  McBenchOptions options;
  options.scene_path =
      args.value("scene").value_or(std::string(FIDPOSE_BENCH_SCENES_DIR) + "/mockup_rotation.yaml");
  if (auto v = args.value("frame")) {
    try {
      std::size_t used = 0;
      options.frame = std::stoi(*v, &used);
      if (used != v->size() || options.frame < 0) throw std::invalid_argument("frame");
    } catch (const std::exception&) {
      throw UsageError("--frame: '" + *v + "' is not a frame index >= 0");
    }
  }
  options.realisations = args.positiveInt("realisations").value_or(options.realisations);
  options.target = args.value("target").value_or("");
  options.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const McBenchResult result = runMcBench(options);
  std::fputs(mcBenchText(result).c_str(), table_out);
  if (json) std::fputs(mcBenchJson(result).c_str(), stdout);
  return 0;
}

/// The imaging-chain section (chain_bench.hpp) alone.
int runChainSection(const ParsedArgs& args, bool json, std::FILE* table_out) {
  ChainBenchOptions options;
  options.poses = args.positiveInt("poses").value_or(options.poses);
  options.realisations = args.positiveInt("realisations").value_or(options.realisations);
  options.only = args.value("only").value_or("");
  options.jobs =
      args.positiveInt("jobs").value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  const ChainBenchResult result = runChainBench(options);
  std::fputs(chainBenchText(result).c_str(), table_out);
  if (json) std::fputs(chainBenchJson(result).c_str(), stdout);
  return 0;
}

/// The node section (node_bench.hpp) alone.
int runNodeSection(const ParsedArgs& args) {
  NodeBenchOptions options;
  options.node_binary = args.value("node-binary").value_or("");
  options.frames = args.positiveInt("frames").value_or(options.frames);
  options.out_dir = args.value("out").value_or("node-bench");
  cv::setNumThreads(1);
  const NodeBenchResult result = runNodeBench(options);
  const std::string text = nodeBenchText(result);
  std::fputs(text.c_str(), stdout);
  const std::string md = options.out_dir + "/node_bench.md";
  writeFileAtomically(md, text);
  std::fprintf(stderr, "bench --node: table written to %s\n", md.c_str());
  return 0;
}

}  // namespace

const Subcommand& benchSubcommand() {
  static const Subcommand command{"bench", "speed and accuracy against OpenCV's and AprilTag's detectors",
                                  kUsage, &runBench};
  return command;
}

}  // namespace fidpose::tools
