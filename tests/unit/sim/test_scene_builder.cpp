// SPDX-License-Identifier: Apache-2.0
#include "sim/scene_builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "image/image_buffer.hpp"
#include "sim/marker_truth.hpp"
#include "sim/renderer.hpp"

using namespace fidpose;
using namespace fidpose;

TEST_CASE("random marker scenes are valid and deterministic", "[sim][scene]") {
  const PinholeRadtan cam = PinholeRadtan::ideal(1280, 960, 1100.0);
  RandomMarkerSceneParams p;
  p.count = 12;
  p.side_px_min = 24;
  p.side_px_max = 260;
  p.max_tilt_rad = 1.0471975511965976;
  Scene a, b;
  REQUIRE(buildRandomMarkerScene(p, cam, 3, &a) == 12);
  REQUIRE(buildRandomMarkerScene(p, cam, 3, &b) == 12);
  std::set<int> ids;
  for (std::size_t i = 0; i < a.markers.size(); ++i) {
    CHECK(a.markers[i].id == b.markers[i].id);
    CHECK(a.markers[i].T_C_M.isApprox(b.markers[i].T_C_M, 0.0));
    ids.insert(a.markers[i].id);
    const MarkerTruth t = markerTruth(a.markers[i], static_cast<int>(i), cam);
    CHECK(t.visible);
    CHECK(t.border_margin_px > p.margin_px);
    CHECK(t.view_angle_rad <= p.max_tilt_rad + 0.02);  // tilt is relative to the ray through the centre
    CHECK(t.side_px > 0.4 * p.side_px_min);
  }
  CHECK(ids.size() == 12);
  SECTION("dot marker scenes use dot counts 1..9") {
    p.style = MarkerStyle::kDots;
    REQUIRE(buildRandomMarkerScene(p, cam, 4, &a) == 12);
    for (const MarkerItem& m : a.markers) {
      CHECK(m.id >= 1);
      CHECK(m.id <= 9);
    }
  }
  SECTION("a crowded request places fewer, still valid markers") {
    p.count = 200;
    p.side_px_min = 200;
    p.side_px_max = 300;
    const int placed = buildRandomMarkerScene(p, cam, 5, &a);
    CHECK(placed < 200);
    CHECK(placed > 3);
  }
}

TEST_CASE("clutter scenes render without markers and vary with the seed", "[sim][scene]") {
  const PinholeRadtan cam = PinholeRadtan::ideal(640, 480, 600.0);
  Renderer r;
  REQUIRE(r.init({640, 480, 4}).ok());
  ImageBuffer img(640, 480);
  Scene s;
  std::set<int> kinds;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const int n = buildClutterScene(ClutterSceneParams{}, cam, seed, &s);
    CHECK(n > 40);
    CHECK(s.markers.empty());
    kinds.insert(static_cast<int>(s.background.kind));
    REQUIRE(r.render(s, cam, SensorParams{30, 220, 0.6, 2.0}, seed, img.mut()).ok());
    CHECK(r.stats().polygons_drawn + r.stats().items_skipped == n);
    CHECK(r.truth().size() == 0);
  }
  CHECK(kinds.size() == 4);
}
