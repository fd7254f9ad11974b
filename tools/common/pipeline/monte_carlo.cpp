// SPDX-License-Identifier: Apache-2.0
#include "tools/common/pipeline/monte_carlo.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "metrology/pose_errors.hpp"
#include "scenario/scenario_renderer.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/pipeline/host_detector.hpp"
#include "tools/common/pipeline/pose_stage.hpp"

namespace fidpose::tools {

DetectorParams detectorParamsForMap(const MarkerMap& map) {
  const MapMarkerKinds kinds = mapMarkerKinds(map);
  if (kinds.dictionaries.size() > static_cast<std::size_t>(kMaxDictionariesPerPass)) {
    throw ToolError("the map uses more than " + std::to_string(kMaxDictionariesPerPass) + " dictionaries");
  }
  DetectorParams params;
  params.detect_dots = kinds.dots;
  params.dictionary_count = 0;
  for (const DictionaryId id : kinds.dictionaries) params.dictionaries[params.dictionary_count++] = id;
  return params;
}

std::size_t monteCarloJobBytes(const SceneSpec& spec) {
  // The renderer's own count of its buffers (scenarioRendererBytes, measured against mallinfo2 in
  // test_scene_limits), then the 8-bit image and the detector's.
  const auto pixels = static_cast<std::size_t>(std::max(0, spec.camera.camera.width)) *
                      static_cast<std::size_t>(std::max(0, spec.camera.camera.height));
  return scenarioRendererBytes(spec) + pixels * (1 + kDetectorBytesPerPixel);
}

std::size_t physicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page);
}

void checkMonteCarloMemory(const SceneSpec& spec, int jobs, int realisations, const std::string& option) {
  const std::size_t threads = static_cast<std::size_t>(std::max(1, std::min(jobs, realisations)));
  const std::size_t per_job = monteCarloJobBytes(spec);
  const std::size_t machine = physicalMemoryBytes();
  if (machine == 0 || threads * per_job <= machine) return;
  const auto mb = [](std::size_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB"; };
  throw UsageError(
      option + " " + std::to_string(jobs) + ": " + std::to_string(threads) + " Monte Carlo jobs of " +
      mb(per_job) + " each (scene '" + spec.name + "' at " + std::to_string(spec.camera.camera.width) + "x" +
      std::to_string(spec.camera.camera.height) + ", supersample " + std::to_string(spec.camera.supersample) +
      ") need " + mb(threads * per_job) + ", more than the machine's " + mb(machine) + "; at most " +
      std::to_string(machine / std::max<std::size_t>(1, per_job)) + " jobs fit");
}

MonteCarloFrame monteCarloFrame(const SceneSpec& spec, int target, const std::string& camera_path,
                                const std::string& map_path, int frame, int realisations, int jobs) {
  MonteCarloFrame out;
  out.frame = frame;
  out.realisations = realisations;
  PoseSettings settings;
  settings.camera_path = camera_path;
  settings.map_path = map_path;
  const auto start = std::chrono::steady_clock::now();

  struct Result {
    bool ok = false;
    ErrorSample sample;
  };
  std::vector<Result> results(static_cast<std::size_t>(realisations));
  std::atomic<int> next{1};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&]() {
    try {
      PoseStage stage(settings);
      HostDetector detector(detectorParamsForMap(stage.map()));
      ScenarioRenderer renderer;
      Status s = renderer.init(spec);
      if (s.ok()) s = renderer.renderFrame(frame);
      if (!s.ok())
        throw ToolError(std::string("frame ") + std::to_string(frame) + ": " +
                        (s.detail ? s.detail : "render failed"));
      const Pose T_C_T = renderer.truth().targets[static_cast<std::size_t>(target)].T_C_T;
      cv::Mat image(spec.camera.camera.height, spec.camera.camera.width, CV_8UC1);
      const CameraModel camera = stage.cameraFor(image.cols, image.rows);
      detector.setCamera(camera);
      for (int k = next++; k <= realisations; k = next++) {
        const ImageViewMut view{image.data, image.cols, image.rows,
                                static_cast<std::ptrdiff_t>(image.step[0])};
        s = renderer.exposeFrame(k, view);
        if (!s.ok()) throw ToolError(s.detail ? s.detail : "render failed");
        const DetectionRun run = detector.detect(image);
        const FramePoses poses = stage.estimate(camera, run.markers);
        Result& r = results[static_cast<std::size_t>(k - 1)];
        if (poses.has_target) {
          r.ok = true;
          r.sample.error = comparePoses(T_C_T, poses.target.refined.T_C_T).error;
          r.sample.covariance = poses.target.refined.cov;
        }
      }
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (first_error.empty()) first_error = e.what();
      next = realisations + 1;
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, std::min(jobs, realisations)); ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (!first_error.empty())
    throw ToolError("Monte Carlo of frame " + std::to_string(frame) + ": " + first_error);
  for (const Result& r : results) {
    if (!r.ok) continue;
    ++out.estimated;
    out.samples.push_back(r.sample);
  }
  out.consistency = summarizeConsistency(out.samples);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace fidpose::tools
