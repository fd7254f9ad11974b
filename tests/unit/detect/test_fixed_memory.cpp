// SPDX-License-Identifier: Apache-2.0
// After init the detector never allocates: counted over 100 frames of varied content, and the limits
// drop and count what does not fit instead of growing.
#include <catch2/catch.hpp>

#include <vector>

#include "detect/detector.hpp"
#include "image/image_buffer.hpp"
#include "sim/scene_builder.hpp"
#include "support/alloc_counter.hpp"
#include "support/render_fixture.hpp"

using namespace fidpose;

namespace {

// 100 frames: marker scenes of several dictionaries and sizes, dot markers, clutter, noise only, flat.
std::vector<ImageBuffer> variedFrames(const PinholeRadtan& cam) {
  test::RenderFixture fx;
  REQUIRE(fx.init(cam, {cam.width, cam.height, 64}).ok());
  Scene& scene = fx.scene;
  std::vector<ImageBuffer> frames;
  for (int f = 0; f < 100; ++f) {
    frames.emplace_back(cam.width, cam.height);
    fx.sensor = SensorParams{};
    fx.sensor.blur_sigma_px = 0.3 + 0.1 * (f % 8);
    fx.sensor.noise_sigma = 1.0 + (f % 4);
    switch (f % 5) {
      case 0:
      case 1: {
        RandomMarkerSceneParams sp;
        sp.count = 4 + f % 30;
        sp.dictionary = (f % 2) ? DictionaryId::DICT_APRILTAG_36h11 : DictionaryId::DICT_6X6_250;
        sp.side_px_min = 16.0;
        sp.side_px_max = 200.0;
        buildRandomMarkerScene(sp, cam, 100 + static_cast<std::uint64_t>(f), &scene);
        break;
      }
      case 2: {
        RandomMarkerSceneParams sp;
        sp.count = 10;
        sp.style = MarkerStyle::kDots;
        buildRandomMarkerScene(sp, cam, 100 + static_cast<std::uint64_t>(f), &scene);
        break;
      }
      case 3: {
        ClutterSceneParams cp;
        buildClutterScene(cp, cam, 100 + static_cast<std::uint64_t>(f), &scene);
        break;
      }
      default:
        scene.clear();
        scene.background = Background{};
        scene.background.a = 0.1 * (f % 10);
        break;
    }
    REQUIRE(fx.render(static_cast<std::uint64_t>(f), frames.back().mut()).ok());
  }
  return frames;
}

// Detects every frame with a detector initialised for them (and given `cam` as its camera when asked),
// counting heap allocations over the detect() calls only. Returns the markers found.
int detectCountingAllocations(const PinholeRadtan& cam, bool with_camera, std::uint64_t* allocations) {
  const std::vector<ImageBuffer> frames = variedFrames(cam);
  Detector det;
  DetectorParams params;
  params.dictionaries[0] = DictionaryId::DICT_6X6_250;
  params.dictionaries[1] = DictionaryId::DICT_APRILTAG_36h11;
  params.dictionary_count = 2;
  params.detect_dots = true;
  DetectorLimits limits;
  limits.max_width = cam.width;
  limits.max_height = cam.height;
  REQUIRE(det.init(limits, params, nullptr).ok());
  if (with_camera)
    REQUIRE(det.setCamera(cam.toCameraModel()).ok());  // allocates the undistortion table, once
  int markers = 0;
  const test::AllocationScope scope;
  for (const ImageBuffer& frame : frames) {
    if (!det.detect(frame.view()).ok()) break;
    markers += static_cast<int>(det.markers().size());
  }
  *allocations = scope.count();
  return markers;
}

}  // namespace

TEST_CASE("detect() performs no heap allocation after init", "[detect]") {
  REQUIRE(test::allocationCountingActive());
  std::uint64_t allocations = 0;
  const int markers = detectCountingAllocations(test::renderCamera(800, 600, 700.0), false, &allocations);
  CHECK(allocations == 0);
  CHECK(markers > 300);  // the frames did exercise decoding and refinement
}

TEST_CASE("detect() with a distorted camera performs no heap allocation after setCamera", "[detect]") {
  REQUIRE(test::allocationCountingActive());
  const PinholeRadtan cam = test::renderCamera(800, 600, 700.0, -0.12, 0.02, 0.001);
  std::uint64_t allocations = 0;
  const int markers = detectCountingAllocations(cam, true, &allocations);
  CHECK(allocations == 0);
  CHECK(markers > 300);
}

TEST_CASE("more candidates or markers than the limits are dropped and counted", "[detect]") {
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(800, 600, 700.0), {800, 600, 64}).ok());
  RandomMarkerSceneParams sp;
  sp.count = 30;
  sp.side_px_min = 30.0;
  sp.side_px_max = 60.0;
  buildRandomMarkerScene(sp, fx.camera, 5, &fx.scene);
  fx.sensor = SensorParams{};
  fx.sensor.noise_sigma = 1.0;
  REQUIRE(fx.render(1).ok());
  const ImageBuffer& image = fx.image;
  int rendered = 0;
  for (const MarkerTruth& t : fx.truth()) rendered += t.visible;
  REQUIRE(rendered >= 20);

  SECTION("markers") {
    Detector det;
    DetectorLimits limits;
    limits.max_width = 800;
    limits.max_height = 600;
    limits.max_markers = 5;
    REQUIRE(det.init(limits, DetectorParams{}).ok());
    REQUIRE(det.detect(image.view()).ok());
    CHECK(det.markers().size() == 5);
    CHECK(det.stats().markers_dropped >= rendered - 5 - 1);
  }
  SECTION("candidates") {
    Detector det;
    DetectorLimits limits;
    limits.max_width = 800;
    limits.max_height = 600;
    limits.max_candidates = 3;
    REQUIRE(det.init(limits, DetectorParams{}).ok());
    REQUIRE(det.detect(image.view()).ok());
    CHECK(det.markers().size() <= 3);
    CHECK(det.stats().candidates_dropped >= rendered - 3 - 1);
  }
  SECTION("contour points") {
    Detector det;
    DetectorLimits limits;
    limits.max_width = 800;
    limits.max_height = 600;
    limits.max_contour_points = 64;  // shorter than any marker's outline
    REQUIRE(det.init(limits, DetectorParams{}).ok());
    REQUIRE(det.detect(image.view()).ok());
    CHECK(det.markers().empty());
    CHECK(det.stats().contours_abandoned >= rendered);
  }
  SECTION("an image larger than the limits is refused, not read") {
    Detector det;
    DetectorLimits limits;
    limits.max_width = 640;
    limits.max_height = 480;
    REQUIRE(det.init(limits, DetectorParams{}).ok());
    const Status s = det.detect(image.view());
    CHECK(s.code == StatusCode::kCapacityExceeded);
    CHECK(det.markers().empty());
  }
}
