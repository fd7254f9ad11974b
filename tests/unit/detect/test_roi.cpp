// SPDX-License-Identifier: Apache-2.0
// Region-of-interest detection: inside the region the binary image is the whole image's, pixel for pixel,
// so markers wholly inside are reported exactly as a full-frame search reports them, in the whole image's
// pixels, with or without a distorted camera; markers cut by the region's edge are not reported.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include "detect/detector.hpp"
#include "detect/threshold.hpp"
#include "image/image_buffer.hpp"
#include "sim/scene_builder.hpp"
#include "support/alloc_counter.hpp"
#include "support/render_fixture.hpp"

using namespace fidpose;

namespace {

constexpr int kWidth = 1000;
constexpr int kHeight = 750;

PinholeRadtan distortedCamera() { return test::renderCamera(kWidth, kHeight, 800.0, -0.15, 0.03, 0.001); }

// A frame of `count` markers (or clutter when count is 0) seen by `cam`.
ImageBuffer renderFrame(const PinholeRadtan& cam, int count, std::uint64_t seed) {
  test::RenderFixture fx;
  REQUIRE(fx.init(cam, {cam.width, cam.height, 4}).ok());
  if (count > 0) {
    RandomMarkerSceneParams sp;
    sp.count = count;
    sp.side_px_min = 30.0;
    sp.side_px_max = 160.0;
    buildRandomMarkerScene(sp, cam, seed, &fx.scene);
  } else {
    ClutterSceneParams cp;
    buildClutterScene(cp, cam, seed, &fx.scene);
  }
  REQUIRE(fx.render(seed).ok());
  return std::move(fx.image);
}

// The region spanned by a marker's corners, grown by `margin` pixels on each side.
PixelRect markerBox(const MarkerDetection& m, int margin) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Point2& c : m.corners) {
    x0 = std::min(x0, c.x);
    y0 = std::min(y0, c.y);
    x1 = std::max(x1, c.x);
    y1 = std::max(y1, c.y);
  }
  const int ix0 = static_cast<int>(std::floor(x0)) - margin;
  const int iy0 = static_cast<int>(std::floor(y0)) - margin;
  return {ix0, iy0, static_cast<int>(std::ceil(x1)) + margin + 1 - ix0,
          static_cast<int>(std::ceil(y1)) + margin + 1 - iy0};
}

bool contains(const PixelRect& outer, const PixelRect& inner) {
  return inner.x0 >= outer.x0 && inner.y0 >= outer.y0 && inner.x0 + inner.width <= outer.x0 + outer.width &&
         inner.y0 + inner.height <= outer.y0 + outer.height;
}

const MarkerDetection* findMarker(const FixedVector<MarkerDetection>& list, const MarkerDetection& m) {
  for (const MarkerDetection& d : list) {
    if (d.kind == m.kind && d.dictionary == m.dictionary && d.id == m.id) return &d;
  }
  return nullptr;
}

// Largest difference of corners (px) and of covariances (px^2) between two detections of one marker.
void differences(const MarkerDetection& a, const MarkerDetection& b, double* corner, double* cov) {
  *corner = 0.0;
  *cov = 0.0;
  for (int c = 0; c < 4; ++c) {
    *corner = std::max({*corner, std::fabs(a.corners[c].x - b.corners[c].x),
                        std::fabs(a.corners[c].y - b.corners[c].y),
                        std::fabs(a.corner_sigma_px[c] - b.corner_sigma_px[c])});
  }
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j)
      *cov = std::max(*cov, std::fabs(a.corners_cov_px2[i][j] - b.corners_cov_px2[i][j]));
  }
}

// Detects `image` in full and in many regions (random ones, one around each marker, one through each
// marker); every marker wholly inside a region comes out of it identical, and nothing else does.
void checkRegions(Detector& det, const ImageView& image, int expected_min_markers) {
  REQUIRE(det.detect(image).ok());
  std::vector<MarkerDetection> full(det.markers().begin(), det.markers().end());
  REQUIRE(static_cast<int>(full.size()) >= expected_min_markers);

  std::vector<PixelRect> regions;
  std::mt19937 rng(11);
  for (int i = 0; i < 40; ++i) {
    const int w = std::uniform_int_distribution<int>(50, image.width)(rng);
    const int h = std::uniform_int_distribution<int>(50, image.height)(rng);
    regions.push_back({std::uniform_int_distribution<int>(-40, image.width - w + 40)(rng),
                       std::uniform_int_distribution<int>(-40, image.height - h + 40)(rng), w, h});
  }
  for (const MarkerDetection& m : full) regions.push_back(markerBox(m, 3));
  int found_inside = 0;
  int cut_dropped = 0;
  for (const PixelRect& roi : regions) {
    REQUIRE(det.detect(image, roi).ok());
    for (const MarkerDetection& m : full) {
      const bool inside = contains(roi, markerBox(m, 3));
      const MarkerDetection* r = findMarker(det.markers(), m);
      if (!inside) {
        cut_dropped += r == nullptr;
        continue;
      }
      REQUIRE(r != nullptr);
      double corner = 1.0, cov = 1.0;
      differences(m, *r, &corner, &cov);
      CHECK(corner == 0.0);
      CHECK(cov == 0.0);
      ++found_inside;
    }
    // Whatever the region reports (a marker reaching into the margin included) is the full frame's.
    for (const MarkerDetection& r : det.markers()) {
      const MarkerDetection* m = nullptr;
      for (const MarkerDetection& f : full) {
        if (f.id == r.id && f.dictionary == r.dictionary) m = &f;
      }
      REQUIRE(m != nullptr);
      double corner = 1.0, cov = 1.0;
      differences(*m, r, &corner, &cov);
      CHECK(corner == 0.0);
      CHECK(cov == 0.0);
    }
  }
  CHECK(found_inside >= static_cast<int>(full.size()) + 20);  // every marker's own box, and random ones
  CHECK(cut_dropped > 0);

  // A region through the middle of each marker: that marker is cut and not reported.
  for (const MarkerDetection& m : full) {
    const PixelRect box = markerBox(m, 0);
    const PixelRect left_half{box.x0 - 50, box.y0 - 50, box.width / 2 + 50, box.height + 100};
    REQUIRE(det.detect(image, left_half).ok());
    CHECK(findMarker(det.markers(), m) == nullptr);
  }
}

}  // namespace

TEST_CASE("a region binarises exactly as the whole image does", "[detect]") {
  const PinholeRadtan cam = test::renderCamera(kWidth, kHeight, 800.0);
  const ImageBuffer frames[2] = {renderFrame(cam, 12, 3), renderFrame(cam, 0, 4)};
  for (const int tile : {3, 4, 5}) {
    AdaptiveThreshold full;
    AdaptiveThreshold part;
    REQUIRE(full.init(kWidth, kHeight, tile, 24));
    REQUIRE(part.init(kWidth, kHeight, tile, 24));
    std::mt19937 rng(static_cast<unsigned>(tile));
    int differing = 0;
    int compared = 0;
    for (const ImageBuffer& frame : frames) {
      full.apply(frame.view());
      for (int i = 0; i < 30; ++i) {
        const int w = std::uniform_int_distribution<int>(1, kWidth)(rng);
        const int h = std::uniform_int_distribution<int>(1, kHeight)(rng);
        const PixelRect r{std::uniform_int_distribution<int>(0, kWidth - w)(rng),
                          std::uniform_int_distribution<int>(0, kHeight - h)(rng), w, h};
        part.apply(frame.view(), r);
        for (int y = -1; y <= h; ++y) {
          const std::uint8_t* p = part.binary() + (y + 1) * part.outStride();
          for (int x = -1; x <= w; ++x) {
            const bool frame_px = x < 0 || y < 0 || x == w || y == h;
            const std::uint8_t expected =
                frame_px ? 0 : full.binary()[(r.y0 + y + 1) * full.outStride() + r.x0 + x + 1];
            differing += p[x + 1] != expected;
            ++compared;
          }
        }
      }
    }
    CHECK(differing == 0);
    CHECK(compared > 1000000);
  }
}

TEST_CASE("markers inside a region are reported exactly as by a full-frame search", "[detect]") {
  Detector det;
  DetectorLimits limits;
  limits.max_width = kWidth;
  limits.max_height = kHeight;
  REQUIRE(det.init(limits, DetectorParams{}).ok());
  const ImageBuffer image = renderFrame(test::renderCamera(kWidth, kHeight, 800.0), 12, 21);
  checkRegions(det, image.view(), 10);
}

TEST_CASE("region detection with a distorted camera matches the full frame", "[detect]") {
  const PinholeRadtan cam = distortedCamera();
  Detector det;
  DetectorLimits limits;
  limits.max_width = kWidth;
  limits.max_height = kHeight;
  REQUIRE(det.init(limits, DetectorParams{}).ok());
  REQUIRE(det.setCamera(cam.toCameraModel()).ok());
  const ImageBuffer image = renderFrame(cam, 12, 22);
  checkRegions(det, image.view(), 10);
}

TEST_CASE("regions are clipped to the image", "[detect]") {
  Detector det;
  DetectorLimits limits;
  limits.max_width = kWidth;
  limits.max_height = kHeight;
  REQUIRE(det.init(limits, DetectorParams{}).ok());
  const ImageBuffer image = renderFrame(test::renderCamera(kWidth, kHeight, 800.0), 12, 23);
  REQUIRE(det.detect(image.view()).ok());
  const std::vector<MarkerDetection> full(det.markers().begin(), det.markers().end());
  const DetectorStats full_stats = det.stats();
  REQUIRE(full.size() >= 10);

  SECTION("a region larger than the image is the full frame") {
    REQUIRE(det.detect(image.view(), {-100, -50, kWidth + 300, kHeight + 200}).ok());
    REQUIRE(det.markers().size() == full.size());
    for (std::size_t i = 0; i < full.size(); ++i) {
      CHECK(det.markers()[i].id == full[i].id);
      CHECK(std::memcmp(det.markers()[i].corners, full[i].corners, sizeof(full[i].corners)) == 0);
    }
    CHECK(det.stats().contours == full_stats.contours);
    CHECK(det.stats().quads == full_stats.quads);
  }
  SECTION("a region partly outside is its part inside") {
    REQUIRE(det.detect(image.view(), {kWidth / 2, -200, kWidth, kHeight}).ok());
    std::vector<int> a;
    for (const MarkerDetection& m : det.markers()) a.push_back(m.id);
    REQUIRE(det.detect(image.view(), {kWidth / 2, 0, kWidth - kWidth / 2, kHeight - 200}).ok());
    std::vector<int> b;
    for (const MarkerDetection& m : det.markers()) b.push_back(m.id);
    CHECK(a == b);
    CHECK(!a.empty());
  }
  SECTION("an empty region finds nothing and succeeds") {
    const PixelRect empties[] = {{0, 0, 0, 0},      {10, 10, -5, 20},           {kWidth, 0, 50, 50},
                                 {-80, 0, 80, 100}, {0, kHeight + 5, 100, 100}, {-2147483647, 0, 100, 10}};
    for (const PixelRect& r : empties) {
      const Status s = det.detect(image.view(), r);
      CHECK(s.ok());
      CHECK(det.markers().empty());
      CHECK(det.stats().contours == 0);
    }
  }
  SECTION("an invalid image is refused as by detect()") {
    const ImageView bad{nullptr, kWidth, kHeight, kWidth};
    CHECK(det.detect(bad, {0, 0, 100, 100}).code == StatusCode::kInvalidArgument);
    CHECK(det.markers().empty());
  }
}

TEST_CASE("region detection fills the stats and timings", "[detect]") {
  static std::int64_t ticks = 0;
  Detector det;
  DetectorLimits limits;
  limits.max_width = kWidth;
  limits.max_height = kHeight;
  REQUIRE(det.init(limits, DetectorParams{}, [] { return ticks += 1000; }).ok());
  const ImageBuffer image = renderFrame(test::renderCamera(kWidth, kHeight, 800.0), 12, 24);
  REQUIRE(det.detect(image.view(), {100, 100, 600, 400}).ok());
  CHECK(det.stats().contours > 0);
  CHECK(det.stats().quads >= static_cast<int>(det.markers().size()));
  CHECK(det.timings().threshold_ns > 0);
  CHECK(det.timings().total_ns >= det.timings().threshold_ns + det.timings().contours_ns);
}

TEST_CASE("region detection performs no heap allocation", "[detect]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  const PinholeRadtan cam = distortedCamera();
  std::vector<ImageBuffer> frames;
  for (int f = 0; f < 6; ++f) frames.push_back(renderFrame(cam, f % 3 == 2 ? 0 : 12, 40 + f));
  Detector det;
  DetectorParams params;
  params.detect_dots = true;
  DetectorLimits limits;
  limits.max_width = kWidth;
  limits.max_height = kHeight;
  REQUIRE(det.init(limits, params).ok());
  REQUIRE(det.setCamera(cam.toCameraModel()).ok());
  int markers = 0;
  std::uint64_t allocations = 0;
  {
    const test::AllocationScope scope;
    for (int i = 0; i < 60; ++i) {
      const PixelRect roi{(i * 37) % 500 - 50, (i * 53) % 400 - 50, 300 + (i * 71) % 700,
                          250 + (i * 29) % 500};
      if (!det.detect(frames[static_cast<std::size_t>(i) % frames.size()].view(), roi).ok()) break;
      markers += static_cast<int>(det.markers().size());
    }
    allocations = scope.count();
  }
  CHECK(allocations == 0);
  CHECK(markers > 100);
}
