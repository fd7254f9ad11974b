// SPDX-License-Identifier: Apache-2.0
// Recall, corner accuracy, honesty of the reported corner sigma and false positives, on scenes rendered
// with exact area sampling (src/sim), fixed seeds.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "detect/detector.hpp"
#include "sim/scene_builder.hpp"
#include "support/render_fixture.hpp"
#include "synthetic_scoring.hpp"

using namespace fidpose;

namespace {

constexpr int kFrames = 200;  // x 12 markers: > 2000 markers per dictionary

test::Score runMarkerScenes(DictionaryId dict, std::uint64_t seed) {
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(1280, 960, 1000.0)).ok());
  Detector det;
  DetectorParams params;
  params.dictionaries[0] = dict;
  params.dictionary_count = 1;
  REQUIRE(det.init(DetectorLimits{}, params).ok());
  test::Score score;
  for (int f = 0; f < kFrames; ++f) {
    RandomMarkerSceneParams sp;
    sp.count = 12;
    sp.dictionary = dict;
    sp.side_px_min = 20.0;
    sp.side_px_max = 400.0;
    sp.max_tilt_rad = 60.0 * M_PI / 180.0;
    buildRandomMarkerScene(sp, fx.camera, seed + static_cast<std::uint64_t>(f), &fx.scene);
    REQUIRE(fx.render(seed * 31 + static_cast<std::uint64_t>(f)).ok());
    REQUIRE(det.detect(fx.image.view()).ok());
    test::scoreFrame(det.markers(), fx.truth(), {}, &score);
  }
  return score;
}

}  // namespace

TEST_CASE("markers of 20-400 px, tilt up to 60 deg: recall, corner error and honest sigma", "[detect]") {
  for (DictionaryId dict : {DictionaryId::DICT_6X6_250, DictionaryId::DICT_APRILTAG_36h11}) {
    const test::Score s = runMarkerScenes(dict, dict == DictionaryId::DICT_6X6_250 ? 1000 : 5000);
    CAPTURE(dictionary(dict).name, s.eligible, s.found, s.false_positives, s.cornerRms(), s.sigmaRatio(),
            s.worst_px);
    CHECK(s.eligible >= 2000);
    CHECK(s.recall() >= 0.99);
    CHECK(s.false_positives == 0);
    CHECK(s.cornerRms() <= 0.08);
    CHECK(s.sigmaRatio() >= 0.7);
    CHECK(s.sigmaRatio() <= 1.4);
  }
}

TEST_CASE("several dictionaries and dot markers in one pass", "[detect]") {
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(1280, 960, 1000.0)).ok());
  Detector det;
  DetectorParams params;
  params.dictionaries[0] = DictionaryId::DICT_6X6_250;
  params.dictionaries[1] = DictionaryId::DICT_APRILTAG_36h11;
  params.dictionaries[2] = DictionaryId::DICT_4X4_50;
  params.dictionary_count = 3;
  params.detect_dots = true;
  REQUIRE(det.init(DetectorLimits{}, params).ok());
  test::Score score;
  const DictionaryId kinds[3] = {DictionaryId::DICT_6X6_250, DictionaryId::DICT_APRILTAG_36h11,
                                 DictionaryId::DICT_4X4_50};
  for (int f = 0; f < 60; ++f) {
    RandomMarkerSceneParams sp;
    sp.count = 12;
    sp.side_px_min = 30.0;
    sp.side_px_max = 300.0;
    sp.max_tilt_rad = 50.0 * M_PI / 180.0;
    buildRandomMarkerScene(sp, fx.camera, 700 + static_cast<std::uint64_t>(f), &fx.scene);
    // Mix the kinds: every fourth marker a dot marker, the others from the three dictionaries (ids below
    // 50 are valid in all of them).
    for (std::size_t i = 0; i < fx.scene.markers.size(); ++i) {
      MarkerItem& m = fx.scene.markers[i];
      if (i % 4 == 3) {
        m.style = MarkerStyle::kDots;
        m.id = 1 + static_cast<int>((i + static_cast<std::size_t>(f)) % 9);
        m.dot_polarity = (f % 2) ? DotPolarity::kBlackDotsOnWhite : DotPolarity::kWhiteDotsOnBlack;
      } else {
        m.dictionary = kinds[i % 3];
        m.id = m.id % 50;
      }
    }
    REQUIRE(fx.render(9000 + static_cast<std::uint64_t>(f)).ok());
    REQUIRE(det.detect(fx.image.view()).ok());
    test::scoreFrame(det.markers(), fx.truth(), {}, &score);
  }
  CAPTURE(score.eligible, score.found, score.false_positives, score.cornerRms(), score.sigmaRatio());
  CHECK(score.eligible >= 600);
  CHECK(score.recall() >= 0.99);
  CHECK(score.false_positives == 0);
  CHECK(score.cornerRms() <= 0.08);
}

TEST_CASE("no detections on 1000 frames of clutter without markers", "[detect]") {
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(640, 480, 600.0), {640, 480, 16}).ok());
  Detector det;
  DetectorParams params;
  params.dictionaries[0] = DictionaryId::DICT_6X6_250;
  params.dictionaries[1] = DictionaryId::DICT_APRILTAG_36h11;
  params.dictionary_count = 2;
  params.detect_dots = true;
  DetectorLimits limits;
  limits.max_width = 640;
  limits.max_height = 480;
  REQUIRE(det.init(limits, params).ok());
  int detections = 0;
  int quads = 0;
  for (int f = 0; f < 1000; ++f) {
    ClutterSceneParams cp;
    buildClutterScene(cp, fx.camera, 40000 + static_cast<std::uint64_t>(f), &fx.scene);
    REQUIRE(fx.render(80000 + static_cast<std::uint64_t>(f)).ok());
    REQUIRE(det.detect(fx.image.view()).ok());
    detections += static_cast<int>(det.markers().size());
    quads += det.stats().quads;
    if (!det.markers().empty()) {
      CAPTURE(f, det.markers()[0].id, det.markers()[0].corners[0].x, det.markers()[0].corners[0].y);
      FAIL_CHECK("a detection in a clutter frame");
    }
  }
  CAPTURE(quads);
  CHECK(detections == 0);
  // The clutter must have offered the decoder real candidates, or the test shows nothing.
  CHECK(quads > 1000);
}

TEST_CASE("a camera's tone curve: corners fitted in linear intensity once it is declared", "[detect]") {
  // The same scenes with every grey level put through out = 255 (in / 255)^(1 / 2.2): fitted as they are,
  // the blurred edges are lopsided and every corner moves towards the dark side by a large fraction of a
  // pixel; with DetectorParams::tone_gamma the fit undoes the curve and the corners are as accurate, and
  // the reported sigma as honest, as on a linear image.
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(1280, 960, 1000.0)).ok());
  fx.sensor.blur_sigma_px = 0.8;
  std::uint8_t curve[256];
  for (int v = 0; v < 256; ++v)
    curve[v] = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(v / 255.0, 1 / 2.2)));
  test::Score as_is, declared;
  for (const bool declare : {false, true}) {
    Detector det;
    DetectorParams params;
    params.tone_gamma = declare ? 2.2 : 1.0;
    REQUIRE(det.init(DetectorLimits{}, params).ok());
    for (int f = 0; f < 40; ++f) {
      RandomMarkerSceneParams sp;
      sp.count = 8;
      sp.side_px_min = 40.0;
      sp.side_px_max = 300.0;
      sp.max_tilt_rad = 50.0 * M_PI / 180.0;
      buildRandomMarkerScene(sp, fx.camera, 7000 + static_cast<std::uint64_t>(f), &fx.scene);
      REQUIRE(fx.render(9000 + static_cast<std::uint64_t>(f)).ok());
      ImageViewMut img = fx.image.mut();
      for (int y = 0; y < img.height; ++y) {
        std::uint8_t* row = img.row(y);
        for (int x = 0; x < img.width; ++x) row[x] = curve[row[x]];
      }
      REQUIRE(det.detect(fx.image.view()).ok());
      test::scoreFrame(det.markers(), fx.truth(), {}, declare ? &declared : &as_is);
    }
  }
  CAPTURE(as_is.eligible, as_is.recall(), as_is.cornerRms(), as_is.sigmaRatio());
  CAPTURE(declared.eligible, declared.recall(), declared.cornerRms(), declared.sigmaRatio());
  CHECK(declared.eligible >= 250);
  CHECK(declared.recall() >= 0.99);
  CHECK(as_is.cornerRms() >= 0.15);
  CHECK(declared.cornerRms() <= 0.05);
  CHECK(declared.sigmaRatio() >= 0.7);
  CHECK(declared.sigmaRatio() <= 1.4);
}

TEST_CASE("the tone curve's exponent is checked at init", "[detect]") {
  for (const double bad : {0.1, 5.5, std::nan(""), -1.0}) {
    Detector det;
    DetectorParams params;
    params.tone_gamma = bad;
    const Status s = det.init(DetectorLimits{}, params);
    CAPTURE(bad);
    CHECK(s.code == StatusCode::kInvalidArgument);
    CHECK(std::string(s.detail != nullptr ? s.detail : "").find("tone_gamma") != std::string::npos);
  }
}
