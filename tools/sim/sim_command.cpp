// SPDX-License-Identifier: Apache-2.0
#include "tools/sim/sim_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "scenario/scenario_renderer.hpp"
#include "tools/common/cli/args.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"
#include "tools/common/pipeline/monte_carlo.hpp"
#include "tools/common/pipeline/scene_output.hpp"

namespace fidpose::tools {
namespace {

constexpr const char* kUsage =
    R"(usage: fidpose sim SCENE --out DIR [--frames N] [--jobs N] [--quiet]

Renders every frame of a scene file (src/scenario/scene_format.md) and writes into DIR:
  frame_000000.png ...  the frames (8-bit grey, area-sampled, deterministic by the scene's seed)
  truth.jsonl           the truth: a header line, then per frame its utime, T_C_T of every target, its
                        motion, and the exact corners of the markers drawn (tools/common/io/truth_file.hpp)
  camera.yaml           the calibration the pipeline is given (the scene's calibration error applied)
  <target>.map.yaml     each target's marker map (nominal marker poses, before placement error)
  scene.yaml            a copy of the scene file (fidpose eval re-renders frames from it)

  --out DIR    output folder (created; existing frames in it are overwritten). Every file is written
               atomically and only inside it
  --frames N   render only the first N frames (N > 0; more than the scene has renders them all)
  --jobs N     rendering threads, 1..64 (default: the number of cores, at most the frames, at most what
               half of the machine's memory holds)
  --quiet      no progress bar (it is shown only on a terminal anyway)

Memory: each job has its own renderer, about (20 k^2 + 4 k + 8) bytes per pixel at supersample k (4 k^2
more with motion_samples > 1), plus 2 bytes per pixel for the image and its PNG: 1280 x 960 at k = 4 is
about 0.42 GB a job, 0.5 GB with motion blur. A scene is refused when one frame needs over 2^26
supersampled pixels (about 2 GiB a job; src/scenario/scene_format.md, "Limits"), and --jobs N when N jobs
need more than half of the machine's memory. The truth of every frame is held until truth.jsonl is written
(at most 2^22 marker entries, about 1.2 GB).

Then, for example:
  fidpose detect DIR --camera DIR/camera.yaml --map DIR/<target>.map.yaml --json > DIR/poses.jsonl
  fidpose eval --truth DIR/truth.jsonl --poses DIR/poses.jsonl --target <target> --out REPORT
)";

constexpr int kMaxJobs = 64;

/// Bytes one rendering job holds: its renderer, the 8-bit image and the PNG being encoded.
std::size_t bytesPerJob(const SceneSpec& spec) {
  const auto pixels = static_cast<std::size_t>(spec.camera.camera.width) *
                      static_cast<std::size_t>(spec.camera.camera.height);
  return scenarioRendererBytes(spec) + 2 * pixels;
}

/// Half of the machine's memory: what the jobs together may hold (0 when unknown: no bound).
std::size_t memoryForJobs() { return physicalMemoryBytes() / 2; }

std::string mib(std::size_t bytes) { return std::to_string((bytes + (std::size_t{1} << 19)) >> 20) + " MiB"; }

/// --jobs, bounded: 1..kMaxJobs, no more than the frames, and no more than half of the memory holds (an
/// explicit --jobs beyond that is refused; the default is lowered to it).
int jobCount(const ParsedArgs& parsed, const SceneSpec& spec, int frames) {
  const std::size_t per_job = bytesPerJob(spec);
  const std::size_t memory = memoryForJobs();
  const int fit =
      memory == 0 ? kMaxJobs : static_cast<int>(std::min<std::size_t>(kMaxJobs, memory / per_job));
  if (auto n = parsed.positiveInt("jobs")) {
    if (*n > kMaxJobs) {
      throw UsageError("--jobs " + std::to_string(*n) + ": at most " + std::to_string(kMaxJobs) + " jobs");
    }
    if (*n > std::max(fit, 1)) {
      throw UsageError("--jobs " + std::to_string(*n) + ": each job needs about " + mib(per_job) +
                       " for this scene, and " + std::to_string(*n) +
                       " jobs would need more than half of the "
                       "machine's memory (" +
                       mib(memory) + "); at most " + std::to_string(std::max(fit, 1)));
    }
    return std::min(*n, std::max(1, frames));
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min({cores, frames, fit}));
}

class ProgressBar {
 public:
  explicit ProgressBar(int total, bool enabled) : total_(total), enabled_(enabled && isatty(2) != 0) {}
  void show(int done) {
    if (!enabled_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int width = 30;
    const int filled = total_ > 0 ? width * done / total_ : width;
    const double fps = s > 0 ? done / s : 0.0;
    const double eta = fps > 0 ? (total_ - done) / fps : 0.0;
    std::fprintf(stderr, "\r[%-*.*s] %d/%d frames  %.1f fps  %.0f s left ", width, filled,
                 "##############################", done, total_, fps, eta);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fputs("\n", stderr);
  }

 private:
  int total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

int run(const std::vector<std::string>& args) {
  const ParsedArgs parsed(
      args, {{"out", true}, {"frames", true}, {"jobs", true}, {"quiet", false}, {"help", false}});
  if (parsed.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (parsed.positional().size() != 1) throw UsageError("give exactly one scene file");
  if (!parsed.value("out")) throw UsageError("--out DIR is required");
  const std::string scene_path = parsed.positional()[0];
  std::string scene_text;
  const SceneSpec spec = loadScene(scene_path, &scene_text);
  int frames = spec.frames;
  if (auto n = parsed.positiveInt("frames")) frames = std::min(frames, *n);
  const int jobs = jobCount(parsed, spec, frames);

  // Every file goes through the output folder: atomically, and only inside it (a target's name is one
  // plain file name, checked by the scene reader and again here).
  const OutputDir out(*parsed.value("out"));
  const std::filesystem::path& out_dir = out.path();

  TruthHeader header;
  header.scene = "scene.yaml";
  header.scene_name = spec.name;
  header.seed = spec.seed;
  header.frames = frames;
  header.width = spec.camera.camera.width;
  header.height = spec.camera.camera.height;
  header.camera = "camera.yaml";
  out.write("scene.yaml", scene_text);
  out.write("camera.yaml", cameraFileText(spec.camera.pipeline_camera));
  for (const TargetSpec& t : spec.targets) {
    header.targets.push_back({t.name, t.name + ".map.yaml"});
    out.write(t.name + ".map.yaml", targetMapText(t));
  }

  std::vector<std::string> lines(static_cast<std::size_t>(frames));
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&]() {
    ScenarioRenderer renderer;
    Status s = renderer.init(spec);
    cv::Mat image(spec.camera.camera.height, spec.camera.camera.width, CV_8UC1);
    const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, 1};
    for (int k = next++; k < frames && s.ok(); k = next++) {
      s = renderer.renderFrame(k);
      const ImageViewMut view{image.data, image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step[0])};
      if (s.ok()) s = renderer.exposeFrame(0, view);
      if (!s.ok()) break;
      const std::string name = frameFileName(k);
      try {
        out.writeImage(name, image, png);
      } catch (const ToolError& e) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = e.what();
        next = frames;
        return;
      }
      const TruthFrame truth = truthFrame(spec, renderer.truth(), renderer.markerTruth().data(),
                                          static_cast<int>(renderer.markerTruth().size()), name);
      lines[static_cast<std::size_t>(k)] = truthFrameLine(truth);
      ++done;
    }
    if (!s.ok()) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (first_error.empty())
        first_error = std::string("rendering failed: ") + (s.detail ? s.detail : "error");
      next = frames;
    }
  };
  ProgressBar bar(frames, !parsed.has("quiet"));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  while (done < frames) {
    {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!first_error.empty()) break;
    }
    bar.show(done);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : threads) t.join();
  bar.show(done);
  bar.finish();
  if (!first_error.empty()) throw ToolError(first_error);

  // One copy of the truth at a time: each frame's line is released once appended.
  std::size_t bytes = 0;
  for (const std::string& l : lines) bytes += l.size() + 1;
  std::string truth = truthHeaderLine(header) + "\n";
  truth.reserve(truth.size() + bytes);
  for (std::string& l : lines) {
    truth += l;
    truth += '\n';
    std::string().swap(l);
  }
  out.write("truth.jsonl", truth);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("fidpose sim: %d frames of %dx%d from '%s' in %.1f s (%.1f fps) -> %s\n", frames, header.width,
              header.height, spec.name.c_str(), s, frames / std::max(s, 1e-9), out_dir.string().c_str());
  return 0;
}

}  // namespace

const Subcommand& simSubcommand() {
  static const Subcommand command{"sim", "render a scene file's frames with exact ground truth", kUsage, run};
  return command;
}

}  // namespace fidpose::tools
