// SPDX-License-Identifier: Apache-2.0
// The edges of the limits: images of exactly the maximum size, strides with garbage in the padding, and
// tiny capacities whose excess must be dropped and counted.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "detector_checks.hpp"
#include "dict/dictionary.hpp"
#include "scenes.hpp"

namespace fidpose::robustness {

namespace {

bool sameResults(const Detector& a_det, const std::vector<MarkerDetection>& a, std::string& why) {
  const FixedVector<MarkerDetection>& b = a_det.markers();
  if (a.size() != b.size()) {
    why = std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " markers";
    return false;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].kind != b[i].kind || a[i].id != b[i].id || a[i].dictionary != b[i].dictionary) {
      why = "marker " + std::to_string(i) + " differs in kind, dictionary or id";
      return false;
    }
    for (int k = 0; k < 4; ++k) {
      if (std::abs(a[i].corners[k].x - b[i].corners[k].x) > 1e-9 ||
          std::abs(a[i].corners[k].y - b[i].corners[k].y) > 1e-9) {
        why = "marker " + std::to_string(i) + " corner " + std::to_string(k) + " moved";
        return false;
      }
    }
  }
  return true;
}

}  // namespace

TEST_CASE("images of exactly the maximum size", "[robustness]") {
  Violations violations;
  Coverage coverage;
  SECTION("default limits (2208 x 1242)") {
    Config config{"default limits, 36h11 + 6x6_250 + dots", DetectorLimits{}, DetectorParams{}, nullptr,
                  false};
    config.params.dictionaries[0] = DictionaryId::DICT_APRILTAG_36h11;
    config.params.dictionaries[1] = DictionaryId::DICT_6X6_250;
    config.params.dictionary_count = 2;
    config.params.detect_dots = true;
    Detector det;
    REQUIRE(initDetector(det, config, violations));
    const int w = config.limits.max_width;
    const int h = config.limits.max_height;
    Rng rng(5);
    for (int i = 0; i < 7; ++i) {
      std::string name;
      TestImage img(w, h);
      switch (i) {
        case 0:
          img.fill(0);
          name = "max size black";
          break;
        case 1:
          img.fill(255);
          name = "max size white";
          break;
        case 2:
          img.noise(rng);
          name = "max size noise";
          break;
        case 3:
          img.checkerboard(7, 3, 1);
          name = "max size checker 7";
          break;
        case 4: img = randomClutter(rng, w, h, w + 32, name); break;
        case 5: img = randomMarkers(rng, w, h, 0, 40, 400, name); break;
        default: {  // 40 markers of a dictionary under test, so that decoding and refinement run
          img.fill(230);
          const Dictionary& dict = dictionary(DictionaryId::DICT_APRILTAG_36h11);
          for (int k = 0; k < 40; ++k) {
            Point2 quad[4];
            squareQuad((k % 8) * (w / 8.0) + 40, (k / 8) * (h / 5.0) + 40, 150, rng.uniformReal(-0.5, 0.5),
                       quad);
            img.drawCodedMarker(quad, dict.codes[k], dict.marker_size);
          }
          img.addNoise(rng, 2.0);
          name = "max size, 40 36h11 markers";
          break;
        }
      }
      detectAndCheck(det, config, img.view(), StatusCode::kOk, name, violations, &coverage);
    }
    CHECK(coverage.markers > 0);
  }
  SECTION("small limits, images of the full width or height") {
    Config config{"limits 100x80, dots", DetectorLimits{}, DetectorParams{}, nullptr, false};
    config.limits.max_width = 100;
    config.limits.max_height = 80;
    config.params.detect_dots = true;
    Detector det;
    REQUIRE(initDetector(det, config, violations));
    Rng rng(6);
    const int sizes[][2] = {{100, 80}, {100, 1}, {1, 80}, {100, 2}, {2, 80}};
    for (const auto& s : sizes) {
      for (int i = 0; i < 20; ++i) {
        std::string name;
        const TestImage img =
            i % 2 ? randomClutter(rng, s[0], s[1], 0, name) : randomMarkers(rng, s[0], s[1], 0, 4, 80, name);
        detectAndCheck(det, config, img.view(), StatusCode::kOk, name, violations, &coverage);
      }
    }
  }
  INFO(violations.report());
  CHECK(violations.empty());
}

TEST_CASE("results do not depend on the stride or on the padding bytes", "[robustness]") {
  Config config{"6x6_250 + 4x4_50 + dots", DetectorLimits{}, DetectorParams{}, nullptr, false};
  config.limits.max_width = 200;
  config.limits.max_height = 150;
  config.params.dictionaries[1] = DictionaryId::DICT_4X4_50;
  config.params.dictionary_count = 2;
  config.params.detect_dots = true;
  Violations violations;
  Detector det;
  REQUIRE(initDetector(det, config, violations));

  Rng rng(8);
  const Padding paddings[] = {Padding::kRandom, Padding::kZero, Padding::kWhite, Padding::kAlternating};
  for (int i = 0; i < 120; ++i) {
    std::string name;
    const int w = rng.uniform(1, 200);
    const int h = rng.uniform(1, 150);
    const TestImage compact = i % 3 ? randomMarkers(rng, w, h, 0, 6, std::max(8, std::min(w, h)), name)
                                    : randomClutter(rng, w, h, 0, name);
    const Status ref = detectAndCheck(det, config, compact.view(), StatusCode::kOk, name, violations);
    if (!ref.ok()) continue;
    const std::vector<MarkerDetection> expected(det.markers().begin(), det.markers().end());
    const std::ptrdiff_t strides[] = {w + 1, w + 3, w + 8, w + 64, 2 * w + 5, 1 << 16};
    for (std::ptrdiff_t stride : strides) {
      if (stride == (1 << 16) && h > 4) continue;  // a huge stride only for a few rows: keeps memory small
      const TestImage padded = compact.restrided(stride, paddings[rng.uniform(0, 3)], rng);
      const std::string what = name + " stride " + std::to_string(stride);
      detectAndCheck(det, config, padded.view(), StatusCode::kOk, what, violations);
      std::string why;
      if (!sameResults(det, expected, why)) violations.add(what, "differs from the compact image: " + why);
    }
  }
  INFO(violations.report());
  CHECK(violations.empty());
}

TEST_CASE("tiny limits drop and count the excess", "[robustness]") {
  constexpr int kW = 320;
  constexpr int kH = 260;
  Violations violations;

  // Scenes with many candidates, markers and long contours.
  std::vector<TestImage> scenes;
  std::vector<std::string> names;
  scenes.push_back(markerGrid(DictionaryId::DICT_4X4_50, 5, 4, 48, 12));
  names.push_back("grid of 20 4x4_50 markers");
  scenes.push_back(markerGrid(DictionaryId::DICT_6X6_250, 4, 3, 64, 12));
  names.push_back("grid of 12 6x6_250 markers");
  {
    TestImage big(kW, kH);
    big.fillRect(60, 40, 260, 200, 0);
    scenes.push_back(big);
    names.push_back("one 200x160 black rectangle");
  }
  {
    TestImage board(kW, kH);
    board.checkerboard(20, 0, 0);
    scenes.push_back(board);
    names.push_back("checker 20");
  }
  {
    TestImage dots(kW, kH);
    Rng rng(9);
    for (int k = 0; k < 6; ++k) {
      Point2 quad[4];
      squareQuad(10 + 100 * (k % 3), 10 + 110 * (k / 3), 90, 0.0, quad);
      dots.drawDotMarker(quad, 1 + k, k % 2 == 1, rng);
    }
    scenes.push_back(dots);
    names.push_back("6 dot markers");
  }

  Config reference_config{"reference", DetectorLimits{}, DetectorParams{}, nullptr, false};
  reference_config.limits.max_width = kW;
  reference_config.limits.max_height = kH;
  for (const Config& tiny : tinyLimitConfigs(kW, kH)) {
    Detector det;
    if (!initDetector(det, tiny, violations)) continue;
    Config ref_cfg = reference_config;
    ref_cfg.params = tiny.params;
    Detector ref;
    REQUIRE(initDetector(ref, ref_cfg, violations));
    for (std::size_t s = 0; s < scenes.size(); ++s) {
      const std::string what = names[s];
      REQUIRE(detectAndCheck(ref, ref_cfg, scenes[s].view(), StatusCode::kOk, what, violations).ok());
      const int ref_markers = static_cast<int>(ref.markers().size());
      const int ref_quads = ref.stats().quads;
      if (!detectAndCheck(det, tiny, scenes[s].view(), StatusCode::kOk, what, violations).ok()) continue;
      const DetectorStats& st = det.stats();
      const int n = static_cast<int>(det.markers().size());
      if (tiny.limits.max_markers == 1 && tiny.limits.max_candidates > 1 &&
          tiny.limits.max_contour_points > 1000) {
        if (n + st.markers_dropped != ref_markers) {
          violations.add(tiny.name + " / " + what,
                         std::to_string(n) + " kept + " + std::to_string(st.markers_dropped) +
                             " dropped != " + std::to_string(ref_markers) + " found without limits");
        }
      }
      if (tiny.limits.max_candidates == 1 && tiny.limits.max_contour_points > 1000 && ref_quads > 1 &&
          st.candidates_dropped != ref_quads - 1) {
        violations.add(tiny.name + " / " + what, std::to_string(ref_quads) + " quads without limits but " +
                                                     std::to_string(st.candidates_dropped) + " dropped");
      }
      if (tiny.limits.max_contour_points <= 16 && s == 2 && st.contours_abandoned < 1) {
        violations.add(tiny.name + " / " + what, "a 720-pixel contour was not abandoned");
      }
    }
    // And random content through the tiny limits.
    Rng rng(10);
    for (int i = 0; i < 150; ++i) {
      std::string name;
      const TestImage img = i % 2 ? randomMarkers(rng, kW / 2, kH / 2, 0, 8, 60, name)
                                  : randomClutter(rng, kW / 2, kH / 2, 0, name);
      detectAndCheck(det, tiny, img.view(), StatusCode::kOk, name, violations);
    }
  }
  INFO(violations.report());
  CHECK(violations.empty());
}

}  // namespace fidpose::robustness
