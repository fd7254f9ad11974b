// SPDX-License-Identifier: Apache-2.0
// The detector's stages on small hand-made inputs: threshold, border following, quad fitting, cell
// reading, edge fitting, dot markers; parameter checks and stage timing.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include <Eigen/Dense>

#include "detect/contours.hpp"
#include "detect/decode.hpp"
#include "detect/detector.hpp"
#include "detect/edge_refine.hpp"
#include "detect/quad_fit.hpp"
#include "detect/threshold.hpp"
#include "dots/dot_layout.hpp"
#include "image/image_buffer.hpp"
#include "sim/scene_builder.hpp"
#include "support/render_fixture.hpp"

using namespace fidpose;

namespace {

ImageBuffer filled(int w, int h, std::uint8_t v) {
  ImageBuffer img(w, h);
  for (int y = 0; y < h; ++y) std::memset(img.mut().row(y), v, static_cast<std::size_t>(w));
  return img;
}

void fillRect(ImageBuffer* img, int x0, int y0, int x1, int y1, std::uint8_t v) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) img->mut().at(x, y) = v;
  }
}

struct Collected {
  std::vector<std::vector<ContourPoint>> contours;
};

bool collect(void* ctx, const ContourPoint* p, int n) {
  static_cast<Collected*>(ctx)->contours.emplace_back(p, p + n);
  return true;
}

}  // namespace

TEST_CASE("threshold: flat images have no dark pixels, dark shapes on bright are dark", "[detect]") {
  AdaptiveThreshold th;
  REQUIRE(th.init(64, 48, 4, 16));
  for (int v : {0, 40, 128, 255}) {
    ImageBuffer img = filled(64, 48, static_cast<std::uint8_t>(v));
    th.apply(img.view());
    int dark = 0;
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 64; ++x) dark += th.binary()[(y + 1) * th.outStride() + x + 1];
    }
    CAPTURE(v);
    CHECK(dark == 0);
  }
  // A wide dark square: its middle is far from any bright pixel at the finest scale, but stays dark.
  ImageBuffer img = filled(64, 48, 220);
  fillRect(&img, 8, 8, 56, 40, 30);
  th.apply(img.view());
  auto bin = [&](int x, int y) { return th.binary()[(y + 1) * th.outStride() + x + 1]; };
  CHECK(bin(32, 24) == 1);
  CHECK(bin(8, 8) == 1);
  CHECK(bin(7, 7) == 0);
  CHECK(bin(2, 2) == 0);
  // The one-pixel frame is zero.
  for (int x = 0; x < 66; ++x) CHECK(th.binary()[x] == 0);
}

TEST_CASE("border following reports outer borders, marks holes and removes small regions", "[detect]") {
  // A ring (outer border + hole), a 2-pixel speck and a solid block, as a binary image with its frame.
  const int w = 40, h = 30;
  const std::ptrdiff_t stride = w + 2;
  std::vector<std::uint8_t> bin(static_cast<std::size_t>(stride * (h + 2)), 0);
  auto set = [&](int x, int y) { bin[static_cast<std::size_t>((y + 1) * stride + x + 1)] = 1; };
  for (int y = 2; y < 20; ++y) {
    for (int x = 2; x < 20; ++x) {
      if (x < 6 || x >= 16 || y < 6 || y >= 16) set(x, y);
    }
  }
  set(30, 5);
  set(31, 5);
  for (int y = 22; y < 28; ++y) {
    for (int x = 25; x < 35; ++x) set(x, y);
  }
  ContourTracer tracer;
  REQUIRE(tracer.init(1000));
  Collected c;
  const ContourStats s = tracer.trace(bin.data(), stride, w, h, 4, collect, &c);
  CHECK(s.outer == 2);
  CHECK(s.holes == 1);
  CHECK(s.small_regions == 1);
  REQUIRE(c.contours.size() == 2);
  // The ring's outer border: 4 * 17 steps around an 18 x 18 square.
  CHECK(c.contours[0].size() == 68);
  // Every reported point lies on a dark pixel with a bright 4-neighbour.
  for (const auto& contour : c.contours) {
    for (const ContourPoint& p : contour) {
      auto at = [&](int x, int y) { return bin[static_cast<std::size_t>((y + 1) * stride + x + 1)]; };
      CHECK(at(p.x, p.y) != 0);
      CHECK(
          (at(p.x - 1, p.y) == 0 || at(p.x + 1, p.y) == 0 || at(p.x, p.y - 1) == 0 || at(p.x, p.y + 1) == 0));
    }
  }
  SECTION("a border longer than the point buffer is abandoned and counted") {
    std::fill(bin.begin(), bin.end(), 0);
    for (int y = 2; y < 20; ++y) {
      for (int x = 2; x < 20; ++x) set(x, y);
    }
    ContourTracer small;
    REQUIRE(small.init(16));
    Collected none;
    const ContourStats s2 = small.trace(bin.data(), stride, w, h, 4, collect, &none);
    CHECK(s2.abandoned == 1);
    CHECK(none.contours.empty());
  }
}

TEST_CASE("quad fitting finds the edges of a dark square half a pixel outside its pixels", "[detect]") {
  const int w = 60, h = 50;
  const std::ptrdiff_t stride = w + 2;
  std::vector<std::uint8_t> bin(static_cast<std::size_t>(stride * (h + 2)), 0);
  for (int y = 10; y < 40; ++y) {
    for (int x = 12; x < 48; ++x) bin[static_cast<std::size_t>((y + 1) * stride + x + 1)] = 1;
  }
  ContourTracer tracer;
  REQUIRE(tracer.init(1000));
  Collected c;
  tracer.trace(bin.data(), stride, w, h, 4, collect, &c);
  REQUIRE(c.contours.size() == 1);
  QuadFilter f;
  f.image_width = w;
  f.image_height = h;
  Quad q;
  REQUIRE(fitQuad(c.contours[0].data(), static_cast<int>(c.contours[0].size()), f, &q));
  // Clockwise on screen; the corners are the square's edges: x in [11.5, 47.5], y in [9.5, 39.5].
  double area2 = 0.0;
  for (int i = 0; i < 4; ++i) area2 += cross(q.corners[i], q.corners[(i + 1) % 4]);
  CHECK(area2 > 0.0);
  for (const Point2& p : q.corners) {
    CHECK((std::fabs(p.x - 11.5) < 0.2 || std::fabs(p.x - 47.5) < 0.2));
    CHECK((std::fabs(p.y - 9.5) < 0.2 || std::fabs(p.y - 39.5) < 0.2));
  }
  SECTION("a triangle is not a quad") {
    std::fill(bin.begin(), bin.end(), 0);
    for (int y = 5; y < 45; ++y) {
      for (int x = 5; x < 5 + (y - 5); ++x) bin[static_cast<std::size_t>((y + 1) * stride + x + 1)] = 1;
    }
    Collected t;
    tracer.trace(bin.data(), stride, w, h, 4, collect, &t);
    REQUIRE(t.contours.size() == 1);
    CHECK_FALSE(fitQuad(t.contours[0].data(), static_cast<int>(t.contours[0].size()), f, &q));
  }
}

TEST_CASE("edge fit: an exactly rendered edge is found to a hundredth of a pixel", "[detect]") {
  // A half-plane edge rendered with exact coverage and blur through the core renderer.
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(200, 160, 300.0), {200, 160, 4}).ok());
  Scene& scene = fx.scene;
  scene.background.a = 1.0;
  const Eigen::Vector2d quad[4] = {{40.3, 30.0}, {170.0, 41.7}, {160.0, 150.0}, {30.0, 140.0}};
  PolygonItem poly;
  poly.image_space = true;
  poly.first_vertex = 0;
  poly.vertex_count = 4;
  poly.reflectance = 0.0;
  for (const auto& v : quad) scene.polygon_vertices.push_back(v);
  scene.polygons.push_back(poly);
  fx.sensor = SensorParams{};
  fx.sensor.blur_sigma_px = 0.8;
  REQUIRE(fx.render(1).ok());
  const ImageBuffer& img = fx.image;
  prepareEdgeModel();
  EdgeFitParams p;
  p.band_px = 3.0;
  p.corner_gap_px = 6.0;
  // Start half a pixel and a little angle off the true side 0 -> 1.
  const Point2 a{quad[0].x() + 0.3, quad[0].y() - 0.4};
  const Point2 b{quad[1].x() - 0.2, quad[1].y() + 0.5};
  EdgeLine line;
  REQUIRE(fitEdge(img.view(), a, b, p, &line));
  // Distance of the true corners to the fitted line.
  for (int k = 0; k < 2; ++k) {
    const Point2 c{quad[k].x(), quad[k].y()};
    CHECK(std::fabs(dot(line.n, c - line.m)) < 0.01);
  }
  CHECK(line.blur_sigma_px == Approx(std::sqrt(0.8 * 0.8 + 1.0 / 12.0)).margin(0.1));
  // Without noise the fit's uncertainty is small but positive.
  CHECK(line.cov[1][1] > 0.0);
  CHECK(std::sqrt(line.cov[1][1]) < 0.01);
}

TEST_CASE("edge fit: a shallow border's inner edge, modelled with the cells beyond it, leaves no bias",
          "[detect]") {
  // The outer edge of a black border 1.8 px deep (a marker's cells foreshortened to that), the cells
  // beyond it bright or dark along the edge, blurred by 0.6 px: the band (1 px either side, as the corner
  // refinement holds it) sees the blurred rise of the bright cells beyond the border. A single step is
  // pulled towards them by several hundredths of a pixel; with the inner edge in the model the line is
  // where it is drawn to a few thousandths (the model's Gaussian stands in for blur and pixel box).
  test::RenderFixture fx;
  RendererLimits limits{200, 160, 4};
  limits.max_supersample = 4;
  REQUIRE(fx.init(test::renderCamera(200, 160, 300.0), limits).ok());
  const Eigen::Vector2d a{30.3, 60.0};
  const Eigen::Vector2d b{170.0, 71.7};
  const Eigen::Vector2d d = (b - a).normalized();
  const Eigen::Vector2d inward{-d.y(), d.x()};  // the dark side of a -> b
  constexpr double kDepth = 1.8;
  constexpr int kCells = 8;
  const std::uint8_t cells[kCells] = {0, 1, 1, 0, 1, 0, 1, 0};  // the border's corner cells are dark
  Scene& scene = fx.scene;
  scene.background.a = 1.0;
  const auto addQuad = [&](const Eigen::Vector2d(&v)[4]) {
    PolygonItem poly;
    poly.image_space = true;
    poly.first_vertex = static_cast<int>(scene.polygon_vertices.size());
    poly.vertex_count = 4;
    poly.reflectance = 0.0;
    for (const auto& x : v) scene.polygon_vertices.push_back(x);
    scene.polygons.push_back(poly);
  };
  // The border strip, then the dark cells beyond it (one cell deep; the band does not reach past them).
  addQuad({a, b, b + kDepth * inward, a + kDepth * inward});
  const double cell = (b - a).norm() / kCells;
  for (int k = 0; k < kCells; ++k) {
    if (cells[k] != 0) continue;
    const Eigen::Vector2d c0 = a + k * cell * d + kDepth * inward;
    const Eigen::Vector2d c1 = a + (k + 1) * cell * d + kDepth * inward;
    addQuad({c0, c1, c1 + kDepth * inward, c0 + kDepth * inward});
  }
  fx.sensor = SensorParams{};
  fx.sensor.blur_sigma_px = 0.6;
  RenderParams supersampled;  // so that the profile does not depend on the edge's sub-pixel phase
  supersampled.supersample = 4;
  REQUIRE(fx.render(1, supersampled).ok());
  const ImageBuffer& img = fx.image;
  prepareEdgeModel();
  EdgeFitParams p;
  p.band_px = 1.0;
  p.corner_gap_px = 4.0;
  const Point2 pa{a.x() + 0.2, a.y() - 0.3};
  const Point2 pb{b.x() - 0.2, b.y() + 0.3};
  // The largest distance of the drawn edge's points to the fitted line, over the fitted stretch.
  const auto worstOffset = [&](const EdgeLine& line) {
    double worst = 0.0;
    for (double t = 0.1; t <= 0.9; t += 0.1) {
      const Eigen::Vector2d x = a + t * (b - a);
      worst = std::max(worst, std::fabs(dot(line.n, Point2{x.x(), x.y()} - line.m)));
    }
    return worst;
  };
  EdgeLine single;
  REQUIRE(fitEdge(img.view(), pa, pb, p, &single));
  EdgeFitParams modelled = p;
  modelled.inner_edge_px = kDepth;
  modelled.inner_cells = cells;
  modelled.inner_cell_count = kCells;
  EdgeLine two_steps;
  REQUIRE(fitEdge(img.view(), pa, pb, modelled, &two_steps));
  CAPTURE(worstOffset(single), worstOffset(two_steps), two_steps.blur_sigma_px);
  CHECK(worstOffset(single) > 0.03);
  CHECK(worstOffset(two_steps) < 0.01);
  CHECK(worstOffset(two_steps) < 0.2 * worstOffset(single));
  CHECK(two_steps.blur_sigma_px == Approx(std::sqrt(0.6 * 0.6 + 1.0 / 12.0)).margin(0.05));
}

TEST_CASE("cell grid reading and the Otsu split", "[detect]") {
  ImageBuffer img = filled(100, 100, 200);
  fillRect(&img, 10, 10, 90, 90, 20);   // 8 x 8 cells of 10 px
  fillRect(&img, 30, 30, 40, 40, 200);  // cell (2, 2) white
  const Point2 q[4] = {{9.5, 9.5}, {89.5, 9.5}, {89.5, 89.5}, {9.5, 89.5}};
  double cells[64];
  REQUIRE(readCellGrid(img.view(), q, 8, cells));
  CHECK(cells[2 * 8 + 2] == Approx(200));
  CHECK(cells[0] == Approx(20));
  const CellClasses cls = splitCells(cells, 64);
  CHECK(cls.dark == Approx(20));
  CHECK(cls.bright == Approx(200));
  GridCode code;
  REQUIRE(readGridCode(cells, 8, 16, 0, &code));
  // Interior 6 x 6, cell (2, 2) is interior (1, 1): bit index 7 from the top.
  CHECK(code.bits == (std::uint64_t{1} << (35 - 7)));
  CHECK(code.border_errors == 0);
}

TEST_CASE("dot markers: 1 to 9 dots identified in both polarities, other shapes not", "[detect]") {
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(640, 480, 600.0), {640, 480, 16}).ok());
  Detector det;
  DetectorParams params;
  params.dictionary_count = 0;
  params.detect_dots = true;
  DetectorLimits limits;
  limits.max_width = 640;
  limits.max_height = 480;
  REQUIRE(det.init(limits, params).ok());
  Scene& scene = fx.scene;
  for (auto polarity : {DotPolarity::kBlackDotsOnWhite, DotPolarity::kWhiteDotsOnBlack}) {
    for (int k = 1; k <= kMaxDots; ++k) {
      RandomMarkerSceneParams sp;
      sp.count = 3;
      sp.style = MarkerStyle::kDots;
      sp.dot_polarity = polarity;
      sp.side_px_min = 50.0;
      sp.side_px_max = 150.0;
      sp.max_tilt_rad = 0.8;
      buildRandomMarkerScene(sp, fx.camera, static_cast<std::uint64_t>(10 * k), &scene);
      for (MarkerItem& m : scene.markers) m.id = k;
      REQUIRE(fx.render(static_cast<std::uint64_t>(k)).ok());
      REQUIRE(det.detect(fx.image.view()).ok());
      CAPTURE(k, static_cast<int>(polarity));
      CHECK(det.markers().size() == scene.markers.size());
      for (const MarkerDetection& d : det.markers()) {
        CHECK(d.kind == MarkerKind::kDots);
        CHECK(d.id == k);
        // The corners are the frame's, in some cyclic order: each is near one rendered corner.
        for (const Point2& c : d.corners) {
          double best = 1e9;
          for (const MarkerTruth& t : fx.truth()) {
            for (const Point2& tc : t.corners) best = std::min(best, std::sqrt(dot(c - tc, c - tc)));
          }
          CHECK(best < 0.1);
        }
      }
    }
  }
  // A dot layout mask is invariant under a half turn.
  for (int k = 1; k <= kMaxDots; ++k) {
    CHECK(rotateDotMask(rotateDotMask(dotLayoutMask(k))) == dotLayoutMask(k));
  }
}

TEST_CASE("bad parameters and images are refused with a reason", "[detect]") {
  Detector det;
  DetectorLimits limits;
  DetectorParams params;
  SECTION("limits") {
    limits.max_width = 0;
    const Status s = det.init(limits, params);
    CHECK(s.code == StatusCode::kInvalidArgument);
    REQUIRE(s.detail != nullptr);
    CHECK(std::string(s.detail).find("max_width") != std::string::npos);
  }
  SECTION("no dictionary and no dots") {
    params.dictionary_count = 0;
    CHECK(det.init(limits, params).code == StatusCode::kInvalidArgument);
  }
  SECTION("unknown dictionary") {
    params.dictionaries[0] = static_cast<DictionaryId>(40);
    CHECK(det.init(limits, params).code == StatusCode::kInvalidArgument);
  }
  SECTION("image views") {
    REQUIRE(det.init(limits, params).ok());
    std::uint8_t px[16] = {};
    CHECK(det.detect(ImageView{nullptr, 4, 4, 4}).code == StatusCode::kInvalidArgument);
    CHECK(det.detect(ImageView{px, 4, 4, 3}).code == StatusCode::kInvalidArgument);
    CHECK(det.detect(ImageView{px, 0, 4, 4}).code == StatusCode::kInvalidArgument);
    CHECK(det.detect(ImageView{px, 4, 4, 4}).ok());
  }
}

TEST_CASE("every stage is timed by name when a clock is given", "[detect]") {
  static std::int64_t ticks = 0;
  auto fake_clock = []() -> std::int64_t { return ticks += 1000; };
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(640, 480, 600.0), {640, 480, 16}).ok());
  RandomMarkerSceneParams sp;
  sp.count = 4;
  buildRandomMarkerScene(sp, fx.camera, 3, &fx.scene);
  fx.sensor = SensorParams{};
  REQUIRE(fx.render(1).ok());
  const ImageBuffer& img = fx.image;
  Detector det;
  DetectorLimits limits;
  limits.max_width = 640;
  limits.max_height = 480;
  REQUIRE(det.init(limits, DetectorParams{}, fake_clock).ok());
  REQUIRE(det.detect(img.view()).ok());
  REQUIRE(det.markers().size() == 4);
  const DetectorTimings& t = det.timings();
  CHECK(t.threshold_ns > 0);
  CHECK(t.contours_ns > 0);
  CHECK(t.quads_ns > 0);
  CHECK(t.decode_ns > 0);
  CHECK(t.refine_ns > 0);
  CHECK(t.threshold_ns + t.contours_ns + t.quads_ns + t.decode_ns + t.refine_ns == t.total_ns);
}

TEST_CASE("the joint corner covariance is symmetric, positive and agrees with the per-corner blocks",
          "[detect]") {
  test::RenderFixture fx;
  REQUIRE(fx.init(test::renderCamera(640, 480, 600.0), {640, 480, 16}).ok());
  RandomMarkerSceneParams sp;
  sp.count = 6;
  buildRandomMarkerScene(sp, fx.camera, 21, &fx.scene);
  REQUIRE(fx.render(5).ok());
  const ImageBuffer& img = fx.image;
  Detector det;
  DetectorLimits limits;
  limits.max_width = 640;
  limits.max_height = 480;
  REQUIRE(det.init(limits, DetectorParams{}).ok());
  REQUIRE(det.detect(img.view()).ok());
  REQUIRE(det.markers().size() == 6);
  for (const MarkerDetection& d : det.markers()) {
    Eigen::Matrix<double, 8, 8> C;
    for (int a = 0; a < 8; ++a) {
      for (int b = 0; b < 8; ++b) C(a, b) = d.corners_cov_px2[a][b];
    }
    CHECK((C - C.transpose()).cwiseAbs().maxCoeff() < 1e-15);
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 8, 8>>(C).eigenvalues().minCoeff() > 0.0);
    for (int c = 0; c < 4; ++c) {
      CHECK(C(2 * c, 2 * c) == Approx(d.corner_cov_px2[c][0]));
      CHECK(C(2 * c, 2 * c + 1) == Approx(d.corner_cov_px2[c][1]));
      CHECK(C(2 * c + 1, 2 * c + 1) == Approx(d.corner_cov_px2[c][2]));
    }
    // Neighbouring corners share a side: correlated. Opposite corners share none: independent.
    CHECK(C.block<2, 2>(0, 2).cwiseAbs().maxCoeff() > 0.0);
    CHECK(C.block<2, 2>(0, 4).cwiseAbs().maxCoeff() == 0.0);
  }
}
