// SPDX-License-Identifier: Apache-2.0
// Invalid configurations and image views: each gets its documented failure and nothing is reported.

#include <catch2/catch.hpp>

#include <climits>
#include <cmath>
#include <limits>
#include <vector>

#include "detector_checks.hpp"
#include "scenes.hpp"

namespace fidpose::robustness {

TEST_CASE("init refuses invalid limits and parameters", "[robustness]") {
  struct Bad {
    const char* what;
    DetectorLimits limits;
    DetectorParams params;
  };
  std::vector<Bad> bad;
  auto add = [&](const char* what, auto&& change) {
    Bad b{what, DetectorLimits{}, DetectorParams{}};
    change(b.limits, b.params);
    bad.push_back(b);
  };
  add("max_width 0", [](DetectorLimits& l, DetectorParams&) { l.max_width = 0; });
  add("max_width -1", [](DetectorLimits& l, DetectorParams&) { l.max_width = -1; });
  add("max_height 0", [](DetectorLimits& l, DetectorParams&) { l.max_height = 0; });
  add("max_height INT_MIN", [](DetectorLimits& l, DetectorParams&) { l.max_height = INT_MIN; });
  add("max_width and max_height INT_MAX", [](DetectorLimits& l, DetectorParams&) {
    l.max_width = INT_MAX;
    l.max_height = INT_MAX;
  });
  add("max_candidates -1", [](DetectorLimits& l, DetectorParams&) { l.max_candidates = -1; });
  add("max_markers -1", [](DetectorLimits& l, DetectorParams&) { l.max_markers = -1; });
  add("max_contour_points -1", [](DetectorLimits& l, DetectorParams&) { l.max_contour_points = -1; });
  add("dictionary_count 5",
      [](DetectorLimits&, DetectorParams& p) { p.dictionary_count = kMaxDictionariesPerPass + 1; });
  add("dictionary_count -1", [](DetectorLimits&, DetectorParams& p) { p.dictionary_count = -1; });
  add("dictionary id 99",
      [](DetectorLimits&, DetectorParams& p) { p.dictionaries[0] = static_cast<DictionaryId>(99); });
  add("dictionary id -1",
      [](DetectorLimits&, DetectorParams& p) { p.dictionaries[0] = static_cast<DictionaryId>(-1); });
  add("second dictionary id 22", [](DetectorLimits&, DetectorParams& p) {
    p.dictionary_count = 2;
    p.dictionaries[1] = static_cast<DictionaryId>(kDictionaryCount);
  });
  add("threshold_tile_px 0", [](DetectorLimits&, DetectorParams& p) { p.threshold_tile_px = 0; });
  add("threshold_tile_px -4", [](DetectorLimits&, DetectorParams& p) { p.threshold_tile_px = -4; });

  for (const Bad& b : bad) {
    INFO(b.what);
    Detector det;
    const Status s = det.init(b.limits, b.params);
    CHECK_FALSE(s.ok());
    CHECK(s.code != StatusCode::kOk);
    // A detector whose init failed still answers detect() with a failure and reports nothing.
    TestImage img(32, 32);
    const Status d = det.detect(img.view());
    CHECK_FALSE(d.ok());
    CHECK(det.markers().empty());
  }
  SECTION("the clearly malformed limits are invalid arguments") {
    Detector det;
    DetectorLimits l;
    l.max_width = -1;
    CHECK(det.init(l, DetectorParams{}).code == StatusCode::kInvalidArgument);
    DetectorParams p;
    p.dictionary_count = kMaxDictionariesPerPass + 1;
    CHECK(det.init(DetectorLimits{}, p).code == StatusCode::kInvalidArgument);
  }
}

TEST_CASE("detect before init fails and reports nothing", "[robustness]") {
  Detector det;
  TestImage img(16, 16);
  CHECK_FALSE(det.detect(img.view()).ok());
  CHECK(det.markers().empty());
}

TEST_CASE("non-finite or extreme parameters are refused or handled", "[robustness]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Config> configs;
  auto add = [&](const char* what, auto&& change) {
    Config c{what, DetectorLimits{}, DetectorParams{}, nullptr, true};
    c.limits.max_width = 96;
    c.limits.max_height = 96;
    change(c.params);
    configs.push_back(c);
  };
  add("min_side_px NaN", [&](DetectorParams& p) { p.min_side_px = nan; });
  add("dp_epsilon_frac NaN", [&](DetectorParams& p) { p.dp_epsilon_frac = nan; });
  add("dp_epsilon_frac 0", [&](DetectorParams& p) { p.dp_epsilon_frac = 0.0; });
  add("max_perimeter_frac inf", [&](DetectorParams& p) { p.max_perimeter_frac = inf; });
  add("min_border_px -inf", [&](DetectorParams& p) { p.min_border_px = -inf; });
  add("max_border_error_frac NaN", [&](DetectorParams& p) { p.max_border_error_frac = nan; });
  add("min_contrast 1000", [&](DetectorParams& p) { p.min_contrast = 1000; });
  add("min_contrast -5", [&](DetectorParams& p) { p.min_contrast = -5; });
  add("threshold_tile_px 10000", [&](DetectorParams& p) { p.threshold_tile_px = 10000; });
  add("min_region_px INT_MAX", [&](DetectorParams& p) { p.min_region_px = INT_MAX; });
  add("max_dots 0 with dots", [&](DetectorParams& p) {
    p.detect_dots = true;
    p.max_dots = 0;
  });
  add("max_dots -3 with dots", [&](DetectorParams& p) {
    p.detect_dots = true;
    p.max_dots = -3;
  });
  add("max_correction_bits INT_MAX", [&](DetectorParams& p) { p.max_correction_bits = INT_MAX; });

  Violations violations;
  Rng rng(7);
  for (const Config& c : configs) {
    Detector det;
    if (!initDetector(det, c, violations)) continue;  // refused with kInvalidArgument: fine
    for (int i = 0; i < 20; ++i) {
      std::string name;
      const TestImage img =
          i % 2 ? randomMarkers(rng, 96, 96, 0, 4, 60, name) : randomClutter(rng, 96, 96, 0, name);
      detectAndCheck(det, c, img.view(), StatusCode::kOk, name, violations);
    }
  }
  INFO(violations.report());
  CHECK(violations.empty());
}

TEST_CASE("invalid image views fail with kInvalidArgument and report nothing", "[robustness]") {
  Config config{"limits 64x64", DetectorLimits{}, DetectorParams{}, nullptr, false};
  config.limits.max_width = 64;
  config.limits.max_height = 64;
  config.params.detect_dots = true;
  Violations violations;
  Detector det;
  REQUIRE(initDetector(det, config, violations));

  std::vector<std::uint8_t> pixels(64 * 64, 0);
  const std::uint8_t* p = pixels.data();
  struct Case {
    const char* what;
    ImageView view;
  };
  const Case cases[] = {
      {"default view", ImageView{}},
      {"null data", {nullptr, 8, 8, 8}},
      {"null data 1x1", {nullptr, 1, 1, 1}},
      {"width 0", {p, 0, 8, 8}},
      {"height 0", {p, 8, 0, 8}},
      {"width and height 0", {p, 0, 0, 0}},
      {"width -1", {p, -1, 8, 8}},
      {"height -7", {p, 8, -7, 8}},
      {"width INT_MIN", {p, INT_MIN, 8, 8}},
      {"height INT_MIN", {p, 8, INT_MIN, 8}},
      {"stride 0", {p, 8, 8, 0}},
      {"stride -8", {p, 8, 8, -8}},
      {"stride < width", {p, 8, 8, 7}},
      {"stride 1 for width 64", {p, 64, 64, 1}},
      {"stride PTRDIFF_MIN", {p, 8, 8, std::numeric_limits<std::ptrdiff_t>::min()}},
  };
  // One valid frame with content first, so that a failure visibly clears the previous results.
  std::string name;
  Rng rng(11);
  const TestImage scene = randomMarkers(rng, 64, 64, 0, 3, 40, name);
  for (const Case& c : cases) {
    detectAndCheck(det, config, scene.view(), StatusCode::kOk, name, violations);
    detectAndCheck(det, config, c.view, StatusCode::kInvalidArgument, c.what, violations);
  }
  INFO(violations.report());
  CHECK(violations.empty());
}

TEST_CASE("images larger than the limits fail with kCapacityExceeded", "[robustness]") {
  Violations violations;
  SECTION("small limits") {
    Config config{"limits 64x48", DetectorLimits{}, DetectorParams{}, nullptr, false};
    config.limits.max_width = 64;
    config.limits.max_height = 48;
    Detector det;
    REQUIRE(initDetector(det, config, violations));
    const int sizes[][2] = {{65, 48},  {64, 49},  {65, 49},   {48, 64},  {1000, 1},
                            {1, 1000}, {128, 96}, {4096, 40}, {40, 4096}};
    Rng rng(3);
    for (const auto& s : sizes) {
      std::string name;
      const TestImage img = randomClutter(rng, s[0], s[1], 0, name);
      detectAndCheck(det, config, img.view(), StatusCode::kCapacityExceeded, name, violations);
      // Exactly at the limits it works again.
      const TestImage fits = randomMarkers(rng, 64, 48, 0, 3, 30, name);
      detectAndCheck(det, config, fits.view(), StatusCode::kOk, name, violations);
    }
    // Sizes far beyond the limits over a one-byte buffer: refused from the size alone, nothing read.
    const std::uint8_t one = 0;
    detectAndCheck(det, config, {&one, INT_MAX, 1, INT_MAX}, StatusCode::kCapacityExceeded, "INT_MAX x 1",
                   violations);
    detectAndCheck(det, config, {&one, 1, INT_MAX, 1}, StatusCode::kCapacityExceeded, "1 x INT_MAX",
                   violations);
    detectAndCheck(det, config, {&one, 64, INT_MAX, std::numeric_limits<std::ptrdiff_t>::max()},
                   StatusCode::kCapacityExceeded, "64 x INT_MAX, huge stride", violations);
  }
  SECTION("default limits") {
    Config config{"default limits", DetectorLimits{}, DetectorParams{}, nullptr, false};
    Detector det;
    REQUIRE(initDetector(det, config, violations));
    const int w = config.limits.max_width;
    const int h = config.limits.max_height;
    const TestImage wide(w + 1, h);
    const TestImage tall(w, h + 1);
    detectAndCheck(det, config, wide.view(), StatusCode::kCapacityExceeded, "max width + 1", violations);
    detectAndCheck(det, config, tall.view(), StatusCode::kCapacityExceeded, "max height + 1", violations);
    // A view of the allowed size inside the too-tall buffer is fine.
    detectAndCheck(det, config, {tall.view().data, w, h, w}, StatusCode::kOk, "max size", violations);
  }
  INFO(violations.report());
  CHECK(violations.empty());
}

TEST_CASE("a failed call leaves the detector working as before", "[robustness]") {
  Config config{"6x6_250 + dots", DetectorLimits{}, DetectorParams{}, nullptr, false};
  config.limits.max_width = 320;
  config.limits.max_height = 240;
  config.params.detect_dots = true;
  Violations violations;
  Detector det;
  REQUIRE(initDetector(det, config, violations));

  const TestImage scene = markerGrid(DictionaryId::DICT_6X6_250, 4, 3, 64, 12);
  REQUIRE(scene.width() <= 320);
  REQUIRE(scene.height() <= 240);
  REQUIRE(det.detect(scene.view()).ok());
  std::vector<MarkerDetection> before(det.markers().begin(), det.markers().end());

  const std::uint8_t one = 0;
  const TestImage too_big(321, 10);
  for (int round = 0; round < 3; ++round) {
    detectAndCheck(det, config, {nullptr, 10, 10, 10}, StatusCode::kInvalidArgument, "null data", violations);
    detectAndCheck(det, config, too_big.view(), StatusCode::kCapacityExceeded, "321 x 10", violations);
    detectAndCheck(det, config, {&one, 1, 1, 0}, StatusCode::kInvalidArgument, "stride 0", violations);
    REQUIRE(det.detect(scene.view()).ok());
    REQUIRE(det.markers().size() == before.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      const MarkerDetection& a = before[i];
      const MarkerDetection& b = det.markers()[i];
      CHECK(a.id == b.id);
      CHECK(a.kind == b.kind);
      for (int k = 0; k < 4; ++k) {
        CHECK(a.corners[k].x == b.corners[k].x);
        CHECK(a.corners[k].y == b.corners[k].y);
      }
    }
  }
  INFO(violations.report());
  CHECK(violations.empty());
}

}  // namespace fidpose::robustness
