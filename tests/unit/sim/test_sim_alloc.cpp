// SPDX-License-Identifier: Apache-2.0
#include "sim/renderer.hpp"

#include <catch2/catch.hpp>

#include "image/image_buffer.hpp"
#include "sim/scene_builder.hpp"
#include "support/alloc_counter.hpp"

using namespace fidpose;
using namespace fidpose;

TEST_CASE("the renderer allocates nothing per frame after init", "[sim][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  PinholeRadtan cam = PinholeRadtan::ideal(1280, 960, 1100.0);
  cam.dist[0] = -0.05;
  Renderer r;
  REQUIRE(r.init({1280, 960, 64}).ok());
  ImageBuffer img(1280, 960);
  Scene scene;
  scene.markers.reserve(64);
  scene.polygons.reserve(256);
  scene.polygon_vertices.reserve(4096);
  RandomMarkerSceneParams p;
  p.dictionary = DictionaryId::DICT_APRILTAG_36h11;
  REQUIRE(buildRandomMarkerScene(p, cam, 1, &scene) > 0);
  REQUIRE(r.render(scene, cam, SensorParams{30, 220, 0.6, 2.0}, 1, img.mut()).ok());  // warm-up
  const test::AllocationScope scope;
  for (std::uint64_t frame = 0; frame < 20; ++frame) {
    if (frame % 2 == 0) {
      buildRandomMarkerScene(p, cam, frame, &scene);
    } else {
      buildClutterScene(ClutterSceneParams{}, cam, frame, &scene);
    }
    REQUIRE(r.renderClean(scene, cam).ok());
    REQUIRE(r.applySensor(SensorParams{30, 220, 0.6, 2.0}, frame, img.mut()).ok());
    REQUIRE(r.applySensor(SensorParams{30, 220, 0.6, 2.0}, frame + 100, img.mut()).ok());
  }
  CHECK(scope.count() == 0);
}

TEST_CASE("the supersampled renderer allocates nothing per frame after init", "[sim][alloc][supersample]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  PinholeRadtan cam = PinholeRadtan::ideal(400, 300, 350.0);
  cam.dist[0] = -0.05;
  Renderer r;
  REQUIRE(r.init({400, 300, 64, 4}).ok());
  ImageBuffer img(400, 300);
  Scene scene;
  scene.markers.reserve(64);
  scene.polygons.reserve(256);
  scene.polygon_vertices.reserve(4096);
  RandomMarkerSceneParams p;
  p.count = 6;
  p.side_px_max = 90.0;
  RenderParams rp;
  rp.supersample = 4;
  REQUIRE(buildRandomMarkerScene(p, cam, 1, &scene) > 0);
  REQUIRE(r.render(scene, cam, SensorParams{30, 220, 0.6, 2.0}, 1, img.mut(), rp).ok());  // warm-up
  const test::AllocationScope scope;
  for (std::uint64_t frame = 0; frame < 6; ++frame) {
    if (frame % 2 == 0) {
      buildRandomMarkerScene(p, cam, frame, &scene);
    } else {
      ClutterSceneParams c;
      c.shapes = 12;
      c.max_size_px = 90.0;
      buildClutterScene(c, cam, frame, &scene);
    }
    rp.supersample = frame % 3 == 2 ? 2 : 4;
    REQUIRE(r.renderClean(scene, cam, rp).ok());
    REQUIRE(r.applySensor(SensorParams{30, 220, 0.6, 2.0}, frame, img.mut()).ok());
    REQUIRE(r.applySensor(SensorParams{30, 220, 0.6, 2.0}, frame + 100, img.mut()).ok());
    REQUIRE(r.applySensor(SensorParams{30, 220, 0.0, 2.0}, frame + 200, img.mut()).ok());
  }
  CHECK(scope.count() == 0);
}

TEST_CASE("motion-blurred exposures and the full sensor model allocate nothing after init",
          "[sim][alloc][motion]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  constexpr int kSub = 5;
  PinholeRadtan cam = PinholeRadtan::ideal(400, 300, 350.0);
  cam.dist[0] = -0.05;
  Renderer r;
  RendererLimits limits{400, 300, 64, 2};
  limits.max_exposure_subframes = kSub;
  REQUIRE(r.init(limits).ok());
  ImageBuffer img(400, 300);
  RandomMarkerSceneParams p;
  p.count = 6;
  p.side_px_max = 90.0;
  Scene subs[kSub];
  for (Scene& s : subs) {
    s.markers.reserve(64);
    s.polygons.reserve(256);
    s.polygon_vertices.reserve(4096);
  }
  // The sub-exposures: one random scene, its markers shifted a little along camera x per sub-exposure.
  auto build = [&](std::uint64_t seed) {
    buildRandomMarkerScene(p, cam, seed, &subs[0]);
    for (int i = 1; i < kSub; ++i) {
      subs[i].markers.clear();
      for (const MarkerItem& m : subs[0].markers) {
        MarkerItem moved = m;
        moved.T_C_M.translation().x() += 0.002 * i;
        subs[i].markers.push_back(moved);
      }
    }
  };
  SensorParams full{30, 220, 0.6, 2.0};
  full.gain_e_per_dn = 8.0;
  full.full_well_e = 1200.0;
  full.vignetting_cos4 = true;
  full.vignetting_v2 = -0.1;
  build(1);
  REQUIRE(r.renderCleanExposure(subs, kSub, cam, RenderParams{}, 2).ok());  // warm-up
  REQUIRE(r.applySensor(full, 1, img.mut()).ok());
  const test::AllocationScope scope;
  for (std::uint64_t frame = 0; frame < 6; ++frame) {
    build(frame + 2);
    RenderParams rp;
    rp.supersample = frame % 2 == 0 ? 1 : 2;
    const int count = frame % 3 == 2 ? 1 : kSub;
    REQUIRE(r.renderCleanExposure(subs, count, cam, rp, count / 2).ok());
    REQUIRE(r.applySensor(full, frame, img.mut()).ok());
    REQUIRE(r.applySensor(full, frame + 100, img.mut()).ok());
    REQUIRE(r.applySensor(SensorParams{30, 220, 0.0, 2.0}, frame + 200, img.mut()).ok());
  }
  CHECK(scope.count() == 0);
}
