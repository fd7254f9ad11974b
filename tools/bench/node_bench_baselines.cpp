// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/node_bench_baselines.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include <opencv2/calib3d.hpp>

#include "platform/clock/monotonic_clock.hpp"
#include "scenario/scenario_renderer.hpp"
#include "tools/bench/bench_detector.hpp"
#include "tools/bench/node_bench_process.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/pipeline/scene_output.hpp"

namespace fidpose::tools {

namespace {

/// A baseline stops after the pass in which its timed calls exceed this many seconds (AprilTag at full
/// resolution takes about half a second per frame).
constexpr double kMethodBudgetS = 10.0;

/// The frames of a scene as the sim source prerenders them, and what solvePnP needs about the board.
struct RenderedScene {
  std::vector<cv::Mat> frames;
  std::map<int, std::array<cv::Point3d, 4>> corners_T;  ///< board corners in T by marker id, metres
  DictionaryId dictionary = DictionaryId::DICT_6X6_250;
  cv::Mat K;
  cv::Mat dist;
};

void check(const Status& s, const std::string& what) {
  if (!s.ok()) throw ToolError(what + ": " + (s.detail != nullptr ? s.detail : "failed"));
}

RenderedScene renderScene(const std::string& path, int frames) {
  const SceneSpec spec = loadScene(path);
  if (spec.targets.empty() || spec.targets.front().markers.empty()) throw ToolError(path + ": no markers");
  RenderedScene out;
  const TargetSpec& target = spec.targets.front();
  out.dictionary = target.markers.front().dictionary;
  for (const MapMarker& m : target.markers) {
    // DESIGN.md's marker frame: corners TL, TR, BR, BL at (-L/2, L/2), (L/2, L/2), (L/2, -L/2), (-L/2, -L/2).
    const double h = 0.5 * m.side_m;
    const std::array<Eigen::Vector3d, 4> corners_M = {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0),
                                                      Eigen::Vector3d(h, -h, 0), Eigen::Vector3d(-h, -h, 0)};
    std::array<cv::Point3d, 4> corners;
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = m.T_T_M() * corners_M[k];
      corners[k] = {p.x(), p.y(), p.z()};
    }
    out.corners_T[m.id] = corners;
  }
  const PinholeRadtan& pc = spec.camera.pipeline_camera;
  out.K = (cv::Mat_<double>(3, 3) << pc.fx, 0, pc.cx, 0, pc.fy, pc.cy, 0, 0, 1);
  out.dist = cv::Mat(1, 8, CV_64F);
  for (int i = 0; i < 8; ++i) out.dist.at<double>(i) = pc.dist[i];

  ScenarioRenderer renderer;
  check(renderer.init(spec), path);
  const int n = std::min(frames, spec.frames);
  for (int k = 0; k < n; ++k) {
    check(renderer.renderFrame(k), path + ": frame " + std::to_string(k));
    cv::Mat image(spec.camera.camera.height, spec.camera.camera.width, CV_8UC1);
    const ImageViewMut view{image.data, image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step[0])};
    check(renderer.exposeFrame(0, view), path + ": frame " + std::to_string(k));
    out.frames.push_back(image);
  }
  return out;
}

/// cv::solvePnP (ITERATIVE) on every detected board marker; false when fewer than one marker is known.
bool solveBoard(const RenderedScene& scene, const std::vector<LabelledQuad>& quads) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const LabelledQuad& q : quads) {
    const auto it = scene.corners_T.find(q.id);
    if (it == scene.corners_T.end()) continue;
    for (std::size_t k = 0; k < 4; ++k) {
      object.push_back(it->second[k]);
      image.emplace_back(q.corners[k].x, q.corners[k].y);
    }
  }
  if (object.size() < 4) return false;
  cv::Mat rvec, tvec;
  try {
    return cv::solvePnP(object, image, scene.K, scene.dist, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception&) {
    return false;
  }
}

BaselineRow timeMethod(BenchDetector& detector, const RenderedScene& scene, int passes,
                       const std::string& frames_from) {
  BaselineRow row;
  row.width = scene.frames.front().cols;
  row.height = scene.frames.front().rows;
  row.method = detector.name() + "+iterative";
  row.frames_from = frames_from;
  row.frames = static_cast<int>(scene.frames.size());
  solveBoard(scene, detector.detect(scene.frames.front()).markers);  // warm-up, not timed
  std::vector<double> wall_us;
  double cpu_us = 0.0;
  double markers = 0.0;
  int poses = 0;
  double spent_us = 0.0;
  for (int pass = 0; pass < passes && spent_us < kMethodBudgetS * 1e6; ++pass) {
    for (const cv::Mat& frame : scene.frames) {
      const std::int64_t c0 = threadCpuTimeNs();
      const std::int64_t t0 = platform::monotonicNs();
      const TimedDetections found = detector.detect(frame);
      const bool solved = solveBoard(scene, found.markers);
      const std::int64_t t1 = platform::monotonicNs();
      const std::int64_t c1 = threadCpuTimeNs();
      wall_us.push_back(static_cast<double>(t1 - t0) * 1e-3);
      spent_us += wall_us.back();
      cpu_us += static_cast<double>(c1 - c0) * 1e-3;
      markers += static_cast<double>(found.markers.size());
      poses += solved ? 1 : 0;
    }
  }
  const auto samples = static_cast<double>(wall_us.size());
  row.samples = static_cast<int>(wall_us.size());
  double sum = 0.0;
  for (double w : wall_us) sum += w;
  row.markers_per_frame = markers / samples;
  row.poses_fraction = poses / samples;
  row.p50_us = percentileOf(wall_us, 0.50);
  row.p99_us = percentileOf(wall_us, 0.99);
  row.cpu_us_per_frame = cpu_us / samples;
  row.fps = sum > 0.0 ? 1e6 * samples / sum : 0.0;
  return row;
}

}  // namespace

double percentileOf(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

std::vector<BaselineRow> runNodeBaselines(const std::string& scene_path, const std::string& twin_scene_path,
                                          int frames, int passes) {
  std::vector<BaselineRow> rows;
  {
    const RenderedScene scene = renderScene(scene_path, frames);
    for (const ArucoRefinement refinement : {ArucoRefinement::kNone, ArucoRefinement::kSubpix}) {
      const std::unique_ptr<BenchDetector> detector = makeOpenCvBenchDetector(refinement, scene.dictionary);
      rows.push_back(timeMethod(*detector, scene, passes, "same frames"));
    }
  }
  const RenderedScene twin = renderScene(twin_scene_path, frames);
  if (twin.dictionary != DictionaryId::DICT_APRILTAG_36h11) {
    throw ToolError(twin_scene_path + ": the twin scene must carry DICT_APRILTAG_36h11 markers");
  }
  for (const float decimate : {1.0F, 2.0F}) {
    const std::unique_ptr<BenchDetector> detector = makeAprilTagBenchDetector(decimate);
    rows.push_back(timeMethod(*detector, twin, passes, "tag36h11 twin"));
  }
  return rows;
}

}  // namespace fidpose::tools
