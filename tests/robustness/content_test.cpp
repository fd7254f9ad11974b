// SPDX-License-Identifier: Apache-2.0
// Thousands of degenerate, structured and random images through several detector configurations: every
// call succeeds and reports only well-formed markers inside the image.

#include <catch2/catch.hpp>

#include <algorithm>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "detector_checks.hpp"
#include "scenes.hpp"

namespace fidpose::robustness {

namespace {

constexpr int kMaxW = 160;
constexpr int kMaxH = 120;

// Runs `make(rng, i, name)` for i < count through every sweep configuration.
template <typename Make>
Coverage sweep(int count, std::uint32_t seed, Make make, Violations& violations) {
  Coverage coverage;
  for (const Config& config : sweepConfigs(kMaxW, kMaxH)) {
    Detector det;
    if (!initDetector(det, config, violations)) continue;
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
      std::string name;
      const TestImage img = make(rng, i, name);
      detectAndCheck(det, config, img.view(), StatusCode::kOk, name, violations, &coverage);
    }
  }
  return coverage;
}

}  // namespace

TEST_CASE("degenerate sizes and uniform images", "[robustness]") {
  const int sizes[][2] = {{1, 1},     {1, 2},  {2, 1},  {2, 2},     {3, 3},     {5, 5},
                          {7, 3},     {1, 17}, {17, 1}, {1, kMaxH}, {kMaxW, 1}, {2, kMaxH},
                          {kMaxW, 2}, {3, 64}, {64, 3}, {8, 8},     {13, 11},   {kMaxW, kMaxH}};
  constexpr int kSizes = static_cast<int>(std::size(sizes));
  constexpr int kContents = 7;
  Violations violations;
  const Coverage coverage = sweep(
      kSizes * kContents, 1,
      [&](Rng& rng, int i, std::string& name) {
        const int w = sizes[i % kSizes][0];
        const int h = sizes[i % kSizes][1];
        TestImage img(w, h);
        name = std::to_string(w) + "x" + std::to_string(h);
        switch (i / kSizes) {
          case 0:
            img.fill(0);
            name += " black";
            break;
          case 1:
            img.fill(255);
            name += " white";
            break;
          case 2:
            img.fill(128);
            name += " grey";
            break;
          case 3:
            img.noise(rng);
            name += " noise";
            break;
          case 4:
            img.checkerboard(1, 0, 0);
            name += " checker 1";
            break;
          case 5:
            img.fill(0);
            img.fillRect(1, 1, w - 1, h - 1, 255);
            name += " black frame";
            break;
          default:
            img.fill(255);
            img.fillRect(1, 1, w - 1, h - 1, 0);
            name += " black inside a white frame";
            break;
        }
        return img;
      },
      violations);
  INFO(violations.report());
  CHECK(violations.empty());
  CHECK(coverage.ok_calls == coverage.calls);
}

TEST_CASE("checkerboards of many cell sizes", "[robustness]") {
  Violations violations;
  const Coverage coverage = sweep(
      150, 2,
      [](Rng& rng, int i, std::string& name) {
        const int cell = i < 60 ? 1 + i : rng.uniform(1, 90);
        const int w = rng.uniform(1, kMaxW);
        const int h = rng.uniform(1, kMaxH);
        TestImage img(w, h);
        std::uint8_t dark = 0, bright = 255;
        if (i % 5 == 1) {  // low contrast, around the min_contrast threshold
          dark = static_cast<std::uint8_t>(rng.uniform(100, 128));
          bright = static_cast<std::uint8_t>(dark + rng.uniform(1, 30));
        } else if (i % 5 == 2) {
          std::swap(dark, bright);
        }
        img.checkerboard(cell, rng.uniform(0, cell), rng.uniform(0, cell), dark, bright);
        name = std::to_string(w) + "x" + std::to_string(h) + " checker cell " + std::to_string(cell);
        if (i % 7 == 3) {
          img.boxBlur(1);
          name += "+blur";
        }
        if (i % 4 == 0) {
          img.addNoise(rng, 3.0);
          name += "+noise";
        }
        return img;
      },
      violations);
  INFO(violations.report());
  CHECK(violations.empty());
  CHECK(coverage.contours > 0);
}

TEST_CASE("random noise shapes and clutter", "[robustness]") {
  Violations violations;
  const Coverage coverage = sweep(
      800, 3,
      [](Rng& rng, int i, std::string& name) {
        const int w = i % 10 == 0 ? rng.uniform(1, 8) : rng.uniform(8, kMaxW);
        const int h = i % 10 == 1 ? rng.uniform(1, 8) : rng.uniform(8, kMaxH);
        return randomClutter(rng, w, h, 0, name);
      },
      violations);
  INFO(violations.report());
  CHECK(violations.empty());
  CHECK(coverage.quads > 0);
}

TEST_CASE("marker-like images with real codes random bits and dot markers also across the edges",
          "[robustness]") {
  Violations violations;
  const Coverage coverage = sweep(
      500, 4,
      [](Rng& rng, int i, std::string& name) {
        const int w = rng.uniform(16, kMaxW);
        const int h = rng.uniform(16, kMaxH);
        return randomMarkers(rng, w, h, 0, 1 + i % 8, std::min(w, h), name);
      },
      violations);
  INFO(violations.report());
  CHECK(violations.empty());
  CHECK(coverage.quads > 0);
  CHECK(coverage.markers > 0);  // the decoders ran on something
}

}  // namespace fidpose::robustness
