// SPDX-License-Identifier: Apache-2.0
// The sim capture hands out exactly the frames the core renderer draws for the scene, loops or ends as
// configured, replays prerendered frames, paces itself, refuses bad scenes with a message naming the
// problem, and never allocates in acquire() and release().
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "platform/capture/sim/sim_source.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "scenario/scenario_renderer.hpp"
#include "scenario/scene_file.hpp"
#include "support/alloc_counter.hpp"

using namespace fidpose;
using namespace fidpose::platform;

namespace {

// Two targets (a moving box with plates and a board) so that ordering, plates and motion blur are all
// exercised, small enough to render quickly.
std::string testScene(double fps, int frames) {
  return "fidpose_scene: 1\nname: capture-test\nseed: 5\ncamera:\n  resolution: [320, 240]\n  fx: 300\n"
         "  distortion: [-0.03, 0.01, 0, 0, 0]\n  frame_rate_hz: " +
         std::to_string(fps) +
         "\n  exposure_s: 0.01\n  motion_samples: 3\n"
         "  sensor: {black_level: 20, white_level: 230, blur_sigma_px: 0.7, read_noise_dn: 1.5}\n"
         "background: {kind: uniform, reflectance: 0.2}\ntargets:\n"
         "  - name: box\n    kind: box\n    size_m: [0.4, 0.3, 0.3]\n    face_reflectance: 0.55\n"
         "    faces:\n"
         "      - {face: +z, grid: {rows: 2, cols: 3, side_m: 0.08, gap_m: 0.035, dictionary: DICT_6X6_250, "
         "first_id: 0}}\n"
         "      - {face: +x, grid: {rows: 1, cols: 2, side_m: 0.08, gap_m: 0.035, dictionary: DICT_6X6_250, "
         "first_id: 10}}\n"
         "    trajectory:\n      kind: rotation_slide\n"
         "      start: {t_m: [0.2, 0, 1.6], rpy_deg: [180, -30, 0]}\n      axis: [0, 1, 0]\n"
         "      pivot_m: [0.2, 0, 1.6]\n      rate_deg_s: 40\n      slide: [0, 0, -1]\n      speed_m_s: 0.1\n"
         "      frames: " +
         std::to_string(frames) +
         "\n"
         "  - name: board\n    kind: board\n"
         "    grid: {rows: 2, cols: 2, side_m: 0.06, gap_m: 0.012, dictionary: DICT_4X4_50, first_id: 30}\n"
         "    trajectory: {kind: static, pose: {t_m: [-0.35, 0.1, 2.2], rpy_deg: [180, 10, 0]}, frames: 1}\n";
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/fidpose_capture_test_" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  return path;
}

// The frames `fidpose sim` writes for the scene, through the core's scenario renderer.
std::vector<std::vector<std::uint8_t>> referenceFrames(const std::string& text) {
  SceneSpec spec;
  REQUIRE(parseSceneFile(text, &spec).ok());
  ScenarioRenderer renderer;
  REQUIRE(renderer.init(spec).ok());
  const int w = spec.camera.camera.width;
  const int h = spec.camera.camera.height;
  std::vector<std::vector<std::uint8_t>> frames;
  for (int k = 0; k < spec.frames; ++k) {
    std::vector<std::uint8_t> image(static_cast<std::size_t>(w * h));
    REQUIRE(renderer.renderFrame(k).ok());
    REQUIRE(renderer.exposeFrame(0, ImageViewMut{image.data(), w, h, w}).ok());
    frames.push_back(std::move(image));
  }
  return frames;
}

bool sameImage(const ImageView& view, const std::vector<std::uint8_t>& expected) {
  if (static_cast<std::size_t>(view.width * view.height) != expected.size()) return false;
  for (int y = 0; y < view.height; ++y)
    if (std::memcmp(view.row(y), expected.data() + static_cast<std::size_t>(y * view.width),
                    static_cast<std::size_t>(view.width)) != 0)
      return false;
  return true;
}

}  // namespace

TEST_CASE("sim frames equal the scenario renderer's frames and loop over the trajectory",
          "[platform_capture]") {
  const std::string text = testScene(20.0, 5);
  const auto reference = referenceFrames(text);
  REQUIRE(reference.size() == 5);
  // Frames differ from one another (the box moves), so equality below is not trivial.
  REQUIRE(reference[0] != reference[4]);

  SimSourceConfig config;
  config.scene_path = writeTemp("loop.yaml", text);
  config.paced = false;
  config.loop = true;
  config.buffers = 3;
  std::unique_ptr<FrameSource> source;
  SimSceneInfo info;
  REQUIRE(openSimSource(config, &source, &info).ok());
  CHECK(info.frames == 5);
  CHECK(info.fps == Approx(20.0));
  CHECK(info.camera.width() == 320);
  CHECK(source->width() == 320);
  CHECK(source->height() == 240);
  CHECK(source->frameRate() == 0.0);
  CHECK(std::string(source->name()) == "sim");
  REQUIRE(source->start().ok());
  CHECK(source->state() == CaptureState::kStreaming);

  std::int64_t first_us = 0;
  for (int k = 0; k < 12; ++k) {
    CapturedFrame f;
    REQUIRE(source->acquire(100, &f).ok());
    CHECK(f.sequence == static_cast<std::uint64_t>(k));
    CHECK(f.scene_frame == k % 5);
    CHECK(sameImage(f.image, reference[static_cast<std::size_t>(k % 5)]));
    if (k == 0) first_us = f.t_capture_us;
    CHECK(f.t_capture_us - first_us == 50000 * k);
    source->release(f.slot);
  }
  CHECK(source->stats().frames == 12);
}

TEST_CASE("without loop the sim source ends after one pass", "[platform_capture]") {
  SimSourceConfig config;
  config.scene_path = writeTemp("once.yaml", testScene(20.0, 3));
  config.paced = false;
  config.loop = false;
  std::unique_ptr<FrameSource> source;
  REQUIRE(openSimSource(config, &source, nullptr).ok());
  REQUIRE(source->start().ok());
  CapturedFrame f;
  for (int k = 0; k < 3; ++k) {
    REQUIRE(source->acquire(100, &f).ok());
    source->release(f.slot);
  }
  const Status end = source->acquire(100, &f);
  CHECK(end.code == StatusCode::kUnavailable);
  CHECK(source->state() == CaptureState::kClosed);
  CHECK(source->acquire(100, &f).code == StatusCode::kUnavailable);
  // start() begins the pass again.
  REQUIRE(source->start().ok());
  REQUIRE(source->acquire(100, &f).ok());
  CHECK(f.scene_frame == 0);
}

TEST_CASE("prerendered sim frames are replayed as views of the stored frames", "[platform_capture]") {
  const std::string text = testScene(20.0, 5);
  const auto reference = referenceFrames(text);
  SimSourceConfig config;
  config.scene_path = writeTemp("prerender.yaml", text);
  config.paced = false;
  config.prerender_frames = 3;
  std::unique_ptr<FrameSource> source;
  REQUIRE(openSimSource(config, &source, nullptr).ok());
  REQUIRE(source->start().ok());
  std::vector<const std::uint8_t*> first_pass;
  for (int k = 0; k < 7; ++k) {
    CapturedFrame f;
    REQUIRE(source->acquire(100, &f).ok());
    CHECK(f.scene_frame == k % 3);
    CHECK(sameImage(f.image, reference[static_cast<std::size_t>(k % 3)]));
    if (k < 3)
      first_pass.push_back(f.image.data);
    else
      CHECK(f.image.data == first_pass[static_cast<std::size_t>(k % 3)]);
    source->release(f.slot);
  }
}

TEST_CASE("the sim source hands out at most buffers minus one frames at once", "[platform_capture]") {
  SimSourceConfig config;
  config.scene_path = writeTemp("held.yaml", testScene(20.0, 4));
  config.paced = false;
  config.buffers = 3;
  std::unique_ptr<FrameSource> source;
  REQUIRE(openSimSource(config, &source, nullptr).ok());
  REQUIRE(source->start().ok());
  CapturedFrame a, b, c;
  REQUIRE(source->acquire(100, &a).ok());
  REQUIRE(source->acquire(100, &b).ok());
  CHECK(a.slot != b.slot);
  CHECK(a.image.data != b.image.data);
  CHECK(source->acquire(100, &c).code == StatusCode::kCapacityExceeded);
  source->release(a.slot);
  REQUIRE(source->acquire(100, &c).ok());
  CHECK(c.sequence == 2);
  // b still holds its own frame: rendering c did not overwrite it.
  CHECK(b.scene_frame == 1);
}

TEST_CASE("a paced sim source waits for each frame's time and times out before it", "[platform_capture]") {
  SimSourceConfig config;
  config.scene_path = writeTemp("paced.yaml", testScene(2.0, 4));  // a frame every 500 ms
  config.paced = true;
  std::unique_ptr<FrameSource> source;
  REQUIRE(openSimSource(config, &source, nullptr).ok());
  CHECK(source->frameRate() == Approx(2.0));
  REQUIRE(source->start().ok());
  CapturedFrame f0, f1;
  REQUIRE(source->acquire(1000, &f0).ok());
  source->release(f0.slot);
  CHECK(source->acquire(0, &f1).code == StatusCode::kTimeout);
  CHECK(source->stats().timeouts == 1);
  REQUIRE(source->acquire(2000, &f1).ok());
  CHECK(f1.sequence == 1);
  CHECK(f1.t_capture_us - f0.t_capture_us == 500000);
  // Never handed out before its capture time.
  CHECK(f1.t_ready_ns >= f1.t_capture_us * 1000);
}

TEST_CASE("a paced sim source drops the frames a late reader missed", "[platform_capture]") {
  SimSourceConfig config;
  config.scene_path = writeTemp("late.yaml", testScene(20.0, 40));  // a frame every 50 ms
  config.paced = true;
  std::unique_ptr<FrameSource> source;
  REQUIRE(openSimSource(config, &source, nullptr).ok());
  REQUIRE(source->start().ok());
  CapturedFrame f0, f1;
  REQUIRE(source->acquire(1000, &f0).ok());
  source->release(f0.slot);
  const std::int64_t resume_ns = monotonicNs() + 175000000;  // three and a half periods later
  std::this_thread::sleep_for(std::chrono::nanoseconds(resume_ns - monotonicNs()));
  REQUIRE(source->acquire(1000, &f1).ok());
  CHECK(f1.sequence >= f0.sequence + 3);
  CHECK(f1.scene_frame == static_cast<std::int64_t>(f1.sequence));
  CHECK(f1.t_capture_us - f0.t_capture_us == 50000 * static_cast<std::int64_t>(f1.sequence - f0.sequence));
  CHECK(source->stats().source_lost == f1.sequence - f0.sequence - 1);
  CHECK(source->stats().frames == 2);
}

TEST_CASE("sim acquire and release allocate nothing", "[platform_capture][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  const std::string path = writeTemp("alloc.yaml", testScene(20.0, 6));
  for (int prerender : {0, 4}) {
    SimSourceConfig config;
    config.scene_path = path;
    config.paced = false;
    config.prerender_frames = prerender;
    std::unique_ptr<FrameSource> source;
    REQUIRE(openSimSource(config, &source, nullptr).ok());
    REQUIRE(source->start().ok());
    int frames = 0;
    const test::AllocationScope scope;
    for (int k = 0; k < 14; ++k) {
      CapturedFrame f;
      if (source->acquire(100, &f).ok()) {
        ++frames;
        source->release(f.slot);
      }
    }
    CHECK(scope.count() == 0);
    CHECK(frames == 14);
  }
}

TEST_CASE("bad sim scenes and configurations are refused with the reason", "[platform_capture]") {
  std::unique_ptr<FrameSource> source;
  SimSourceConfig config;
  config.paced = false;

  config.scene_path = "/nonexistent/fidpose_scene.yaml";
  Status s = openSimSource(config, &source, nullptr);
  CHECK(s.code == StatusCode::kIoError);
  REQUIRE(s.detail != nullptr);
  CHECK_THAT(s.detail, Catch::Contains("/nonexistent/fidpose_scene.yaml"));
  CHECK(source == nullptr);

  std::string bad = testScene(20.0, 4);
  bad.replace(bad.find("fx: 300"), 7, "fx: -300");
  config.scene_path = writeTemp("bad.yaml", bad);
  s = openSimSource(config, &source, nullptr);
  CHECK(s.code == StatusCode::kParseError);
  REQUIRE(s.detail != nullptr);
  CHECK_THAT(s.detail, Catch::Contains("bad.yaml") && Catch::Contains("line 6") && Catch::Contains("fx"));
  CHECK(source == nullptr);

  config.scene_path = writeTemp("good.yaml", testScene(20.0, 4));
  config.buffers = 1;
  s = openSimSource(config, &source, nullptr);
  CHECK(s.code == StatusCode::kInvalidArgument);
  CHECK_THAT(s.detail, Catch::Contains("buffers"));
  config.buffers = 4;
  config.prerender_frames = -2;
  CHECK(openSimSource(config, &source, nullptr).code == StatusCode::kInvalidArgument);
  CHECK(source == nullptr);

  // A map too small for the first target is refused, naming the target.
  config.prerender_frames = 0;
  MarkerMap small;
  REQUIRE(small.init(2).ok());
  SimSceneInfo info;
  info.map = &small;
  s = openSimSource(config, &source, &info);
  CHECK(s.code == StatusCode::kCapacityExceeded);
  CHECK_THAT(s.detail, Catch::Contains("box"));
}

TEST_CASE("the built-in sim scene is the node's mock-up and fills the scene info", "[platform_capture]") {
  CHECK(defaultSimSceneText().find("name: mockup-rotation") != std::string_view::npos);
  SimSourceConfig config;
  config.paced = false;
  MarkerMap map;
  REQUIRE(map.init(64).ok());
  SimSceneInfo info;
  info.map = &map;
  std::unique_ptr<FrameSource> source;
  const Status s = openSimSource(config, &source, &info);
  INFO((s.detail != nullptr ? s.detail : ""));
  REQUIRE(s.ok());
  CHECK(info.frames == 60);
  CHECK(info.fps == Approx(10.0));
  CHECK(info.camera.width() == 1280);
  CHECK(info.camera.height() == 960);
  CHECK(info.camera.fx() == Approx(1100.0));
  CHECK(info.camera.validate().ok());
  CHECK(map.size() == 14);
  CHECK(std::string(map.name()) == "mockup");
  REQUIRE(source->start().ok());
  CapturedFrame f;
  REQUIRE(source->acquire(1000, &f).ok());
  CHECK(f.image.width == 1280);
  CHECK(f.scene_frame == 0);
}
