// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/mc_bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <opencv2/calib3d.hpp>

#include "metrology/consistency.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "scenario/scenario_renderer.hpp"
#include "tools/bench/bench_detector.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"
#include "tools/common/pipeline/host_detector.hpp"
#include "tools/common/pipeline/monte_carlo.hpp"
#include "tools/common/pipeline/pose_stage.hpp"
#include "tools/common/pipeline/scene_output.hpp"

namespace fidpose::tools {

namespace {

constexpr double kTargetSeconds = 5.0;
constexpr double kRadToDeg = 57.29577951308232;

double elapsedMs(std::int64_t t0, std::int64_t t1) { return static_cast<double>(t1 - t0) * 1e-6; }

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

/// The estimates of one method over the realisations.
struct Accumulator {
  std::string method;
  bool has_covariance = false;
  std::vector<double> total_ms;
  std::vector<double> detect_ms;
  std::vector<ErrorSample> samples;
};

/// A baseline: a detector and the solvePnP flags it is followed by.
struct Baseline {
  std::unique_ptr<BenchDetector> detector;
  std::vector<std::pair<std::string, int>> solvers;  ///< (name, cv::SolvePnPMethod)
  std::size_t first_row = 0;                         ///< index of its first accumulator
};

/// cv::solvePnP on every detected marker of the map (dictionary `dictionary`) against its map corners.
std::optional<Pose> solveOnMap(const std::vector<LabelledQuad>& quads, const MarkerMap& map,
                               DictionaryId dictionary, const cv::Mat& K, const cv::Mat& dist, int flag) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const LabelledQuad& q : quads) {
    const int i = map.find(dictionary, q.id);
    if (i < 0) continue;
    const auto& corners = map.cornersT(static_cast<std::size_t>(i));
    for (std::size_t k = 0; k < 4; ++k) {
      object.emplace_back(corners[k].x(), corners[k].y(), corners[k].z());
      image.emplace_back(q.corners[k].x, q.corners[k].y);
    }
  }
  if (object.size() < 4) return std::nullopt;
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, K, dist, rvec, tvec, false, flag)) return std::nullopt;
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
    T.translation()(r) = tvec.at<double>(r);
  }
  if (!T.matrix().allFinite()) return std::nullopt;
  return T;
}

McBenchRow rowFrom(const Accumulator& acc) {
  McBenchRow row;
  row.method = acc.method;
  row.realisations = static_cast<int>(acc.total_ms.size());
  row.poses = static_cast<int>(acc.samples.size());
  row.median_ms = median(acc.total_ms);
  row.median_detect_ms = median(acc.detect_ms);
  row.has_covariance = acc.has_covariance;
  if (!acc.samples.empty()) {
    Vector6d sq = Vector6d::Zero();
    for (const ErrorSample& s : acc.samples) sq += s.error.cwiseAbs2();
    const Vector6d rms = (sq / static_cast<double>(acc.samples.size())).cwiseSqrt();
    row.rms_position_mm = rms.head<3>() * 1e3;
    row.rms_rotation_deg = rms.tail<3>() * kRadToDeg;
  }
  if (acc.has_covariance) {
    if (const auto summary = summarizeConsistency(acc.samples)) {
      row.mean_nees = summary->mean_nees;
      row.coverage95 = summary->fraction_inside_95;
    }
  }
  return row;
}

/// A temporary folder removed when it goes out of scope.
struct TempFolder {
  std::filesystem::path path;
  TempFolder() {
    path = std::filesystem::temp_directory_path() / ("fidpose-mc-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
  }
  ~TempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const {
    const std::string file = (path / name).string();
    writeFileAtomically(file, text);
    return file;
  }
};

int targetIndex(const SceneSpec& spec, const std::string& name) {
  if (spec.targets.empty()) throw ToolError("the scene has no target");
  if (name.empty()) return 0;
  for (std::size_t i = 0; i < spec.targets.size(); ++i) {
    if (spec.targets[i].name == name) return static_cast<int>(i);
  }
  throw ToolError("the scene has no target '" + name + "'");
}

void check(const Status& s, const std::string& what) {
  if (!s.ok()) throw ToolError(what + ": " + (s.detail ? s.detail : "failed"));
}

}  // namespace

McBenchResult runMcBench(const McBenchOptions& options) {
  if (options.realisations > kMaxMonteCarloRealisations) {
    throw UsageError("--realisations: " + std::to_string(options.realisations) +
                     " is more than the limit of " + std::to_string(kMaxMonteCarloRealisations));
  }
  const SceneSpec spec = loadScene(options.scene_path);
  const int target = targetIndex(spec, options.target);
  const TargetSpec& target_spec = spec.targets[static_cast<std::size_t>(target)];
  const int frame = options.frame < 0 ? spec.frames / 2 : options.frame;
  if (frame >= spec.frames) {
    throw ToolError("--frame " + std::to_string(frame) + ": the scene has " + std::to_string(spec.frames) +
                    " frames");
  }
  McBenchResult result;
  result.scene_name = spec.name;
  result.target_name = target_spec.name;
  result.frame = frame;
  result.width = spec.camera.camera.width;
  result.height = spec.camera.camera.height;
  result.map_markers = static_cast<int>(target_spec.markers.size());
  result.realisations = options.realisations;

  const TempFolder temp;
  const std::string camera_path = temp.write("camera.yaml", cameraFileText(spec.camera.pipeline_camera));
  const std::string map_path = temp.write("map.yaml", targetMapText(target_spec));
  PoseStage stage(PoseSettings{camera_path, std::nullopt, map_path});
  HostDetector detector(detectorParamsForMap(stage.map()));

  // The baselines detect one dictionary: that of the map's first coded marker.
  std::optional<DictionaryId> dictionary;
  bool other_markers = false;
  for (const MapMarker& m : target_spec.markers) {
    if (m.kind != MarkerKind::kDictionary) {
      other_markers = true;
    } else if (!dictionary) {
      dictionary = m.dictionary;
    } else {
      other_markers = other_markers || m.dictionary != *dictionary;
    }
  }
  std::vector<Accumulator> accs(1);
  accs[0].method = "fidpose";
  accs[0].has_covariance = true;
  std::vector<Baseline> baselines;
  if (dictionary) {
    result.dictionary = fidpose::dictionary(*dictionary).name;
    const std::vector<std::pair<std::string, int>> solvers = {{"iterative", cv::SOLVEPNP_ITERATIVE},
                                                              {"sqpnp", cv::SOLVEPNP_SQPNP}};
    baselines.push_back({makeOpenCvBenchDetector(ArucoRefinement::kNone, *dictionary), solvers, 0});
    baselines.push_back({makeOpenCvBenchDetector(ArucoRefinement::kSubpix, *dictionary), solvers, 0});
    if (*dictionary == DictionaryId::DICT_APRILTAG_36h11) {
      baselines.push_back({makeAprilTagBenchDetector(1.0F), solvers, 0});
      baselines.push_back({makeAprilTagBenchDetector(2.0F), solvers, 0});
    } else {
      result.note =
          std::string("AprilTag 3: n/a (the target's markers are ") + result.dictionary + ", not tag36h11)";
    }
    if (other_markers) {
      result.note += std::string(result.note.empty() ? "" : "; ") + "the baselines detect " +
                     result.dictionary + " only: the map's other markers are left to fidpose";
    }
    for (Baseline& b : baselines) {
      b.first_row = accs.size();
      for (const auto& solver : b.solvers) {
        Accumulator acc;
        acc.method = b.detector->name() + "+" + solver.first;
        accs.push_back(acc);
      }
    }
  } else {
    result.note = "no coded markers in the map: no OpenCV or AprilTag baseline";
  }

  ScenarioRenderer renderer;
  check(renderer.init(spec), "scene " + spec.name);
  const std::int64_t r0 = platform::monotonicNs();
  check(renderer.renderFrame(frame), "frame " + std::to_string(frame));
  result.render_ms = elapsedMs(r0, platform::monotonicNs());
  const Pose T_C_T = renderer.truth().targets[static_cast<std::size_t>(target)].T_C_T;
  for (const MarkerOwner& o : renderer.truth().owners) result.visible_markers += o.target == target;

  cv::Mat image(result.height, result.width, CV_8UC1);
  const ImageViewMut view{image.data, image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step[0])};
  const CameraModel camera = stage.cameraFor(image.cols, image.rows);
  detector.setCamera(camera);
  const PinholeRadtan& pc = spec.camera.pipeline_camera;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << pc.fx, 0, pc.cx, 0, pc.fy, pc.cy, 0, 0, 1);
  const cv::Mat dist(1, 8, CV_64F, const_cast<double*>(pc.dist));

  std::fprintf(stderr, "bench: Monte Carlo of %s frame %d, %d realisations, single-threaded...\n",
               spec.name.c_str(), frame, options.realisations);
  std::vector<double> noise_ms;
  // Realisation 0 (the frame `fidpose sim` writes) warms every method up, untimed; 1..N are measured.
  for (int k = 0; k <= options.realisations; ++k) {
    const bool timed = k > 0;
    const std::int64_t n0 = platform::monotonicNs();
    check(renderer.exposeFrame(k, view), "realisation " + std::to_string(k));
    if (timed) noise_ms.push_back(elapsedMs(n0, platform::monotonicNs()));

    const DetectionRun run = detector.detect(image);
    const std::int64_t p0 = platform::monotonicNs();
    const FramePoses poses = stage.estimate(camera, run.markers);
    const double pose_ms = elapsedMs(p0, platform::monotonicNs());
    if (timed) {
      accs[0].detect_ms.push_back(run.time_ms);
      accs[0].total_ms.push_back(run.time_ms + pose_ms);
      if (poses.has_target) {
        ErrorSample s;
        s.error = comparePoses(T_C_T, poses.target.refined.T_C_T).error;
        s.covariance = poses.target.refined.cov;
        accs[0].samples.push_back(s);
      }
    }
    for (Baseline& b : baselines) {
      const TimedDetections found = b.detector->detect(image);
      for (std::size_t j = 0; j < b.solvers.size(); ++j) {
        const std::int64_t s0 = platform::monotonicNs();
        const std::optional<Pose> T =
            solveOnMap(found.markers, stage.map(), *dictionary, K, dist, b.solvers[j].second);
        const double solve_ms = elapsedMs(s0, platform::monotonicNs());
        if (!timed) continue;
        Accumulator& acc = accs[b.first_row + j];
        acc.detect_ms.push_back(found.time_ms);
        acc.total_ms.push_back(found.time_ms + solve_ms);
        if (T) acc.samples.push_back({comparePoses(T_C_T, *T).error, Matrix6d::Identity()});
      }
    }
  }
  result.noise_median_ms = median(noise_ms);
  for (const Accumulator& acc : accs) result.rows.push_back(rowFrom(acc));
  for (McBenchRow& row : result.rows) row.time_ratio = row.median_ms / result.rows.front().median_ms;

  std::fprintf(stderr,
               "bench: the same through monteCarloFrame (fidpose eval's Monte Carlo), %d threads...\n",
               options.jobs);
  const MonteCarloFrame mc =
      monteCarloFrame(spec, target, camera_path, map_path, frame, options.realisations, options.jobs);
  result.pipeline_seconds = mc.seconds;
  result.pipeline_jobs = options.jobs;
  result.pipeline_poses = mc.estimated;
  char what[160];
  std::snprintf(what, sizeof what, "%d realisations of a %dx%d frame, render + detect + pose, s",
                options.realisations, result.width, result.height);
  result.target = {what, mc.seconds, kTargetSeconds, mc.seconds <= kTargetSeconds};
  return result;
}

}  // namespace fidpose::tools
