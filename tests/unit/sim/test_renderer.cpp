// SPDX-License-Identifier: Apache-2.0
#include "sim/renderer.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "image/image_buffer.hpp"
#include "sim/dot_marker.hpp"

using namespace fidpose;
using namespace fidpose;

namespace {

/// A marker of side `side_m` at depth `z`, rotated by `spin` about its normal and tilted by `tilt` about
/// the camera x axis, centred on the optical axis.
MarkerItem marker(double side_m, double z, double spin, double tilt) {
  MarkerItem m;
  m.side_m = side_m;
  m.id = 17;
  m.T_C_M = Eigen::Isometry3d::Identity();
  // Facing the camera: marker z toward -camera z, marker y up = camera -y.
  Eigen::Matrix3d facing;
  facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  m.T_C_M.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() * facing *
                     Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.T_C_M.translation() = Eigen::Vector3d(0.0, 0.0, z);
  return m;
}

float clean(const Renderer& r, int x, int y) { return r.cleanData()[y * r.cleanStride() + x]; }

/// The edge position along a row (vertical-ish edge) or column from the clean image: the dark mass in a
/// 17-pixel window across the edge locates the edge exactly for a straight edge (its mean over the pixel).
double edgeCrossing(const Renderer& r, bool along_row, int line, double estimate) {
  const int s = static_cast<int>(std::floor(estimate)) - 8;
  const int e = s + 16;
  auto value = [&](int i) { return along_row ? clean(r, i, line) : clean(r, line, i); };
  double dark = 0.0;
  for (int i = s; i <= e; ++i) dark += 1.0 - value(i);
  const bool dark_first = value(s) < 0.5;
  return dark_first ? (s - 0.5) + dark : (e + 0.5) - dark;
}

struct Line {
  double a, b, c;  ///< a x + b y = c
};

/// Least-squares line through the edge between corners p and q, measured from the image.
Line fitEdge(const Renderer& r, Point2 p, Point2 q) {
  const bool vertical = std::abs(q.y - p.y) > std::abs(q.x - p.x);
  std::vector<Point2> pts;
  const double t0 = vertical ? std::min(p.y, q.y) : std::min(p.x, q.x);
  const double t1 = vertical ? std::max(p.y, q.y) : std::max(p.x, q.x);
  for (int t = static_cast<int>(std::ceil(t0 + 20)); t <= static_cast<int>(std::floor(t1 - 20)); ++t) {
    const double f = vertical ? (t - p.y) / (q.y - p.y) : (t - p.x) / (q.x - p.x);
    const double est = vertical ? p.x + f * (q.x - p.x) : p.y + f * (q.y - p.y);
    const double m = edgeCrossing(r, vertical, t, est);
    pts.push_back(vertical ? Point2{m, double(t)} : Point2{double(t), m});
  }
  // Fit u = k v + d with v the line coordinate.
  double sv = 0, su = 0, svv = 0, suv = 0;
  for (const Point2& pt : pts) {
    const double v = vertical ? pt.y : pt.x, u = vertical ? pt.x : pt.y;
    sv += v, su += u, svv += v * v, suv += u * v;
  }
  const double n = static_cast<double>(pts.size());
  const double k = (n * suv - sv * su) / (n * svv - sv * sv);
  const double d = (su - k * sv) / n;
  return vertical ? Line{1.0, -k, d} : Line{-k, 1.0, d};
}

Point2 intersect(Line l, Line m) {
  const double det = l.a * m.b - l.b * m.a;
  return {(l.c * m.b - l.b * m.c) / det, (l.a * m.c - l.c * m.a) / det};
}

}  // namespace

TEST_CASE("corner ground truth agrees with the rendered edges to far below 0.01 px", "[sim][renderer]") {
  Renderer r;
  REQUIRE(r.init({1280, 960, 16}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(1280, 960, 1000.0);
  Scene scene;
  scene.background.a = 1.0;
  for (double spin : {0.35, 1.2, 2.6}) {
    for (double tilt : {0.0, 0.5}) {
      scene.markers = {marker(0.5, 1.0, spin, tilt)};
      REQUIRE(r.renderClean(scene, cam).ok());
      REQUIRE(r.truth().size() == 1);
      const MarkerTruth& t = r.truth()[0];
      REQUIRE(t.visible);
      Line lines[4];
      for (int i = 0; i < 4; ++i) lines[i] = fitEdge(r, t.corners[i], t.corners[(i + 1) % 4]);
      for (int i = 0; i < 4; ++i) {
        const Point2 c = intersect(lines[(i + 3) % 4], lines[i]);
        INFO("spin " << spin << " tilt " << tilt << " corner " << i);
        CHECK(std::abs(c.x - t.corners[i].x) < 1e-3);
        CHECK(std::abs(c.y - t.corners[i].y) < 1e-3);
      }
    }
  }
}

TEST_CASE("rendered edges follow the distorted projection", "[sim][renderer]") {
  Renderer r;
  REQUIRE(r.init({1280, 960, 16}).ok());
  PinholeRadtan cam = PinholeRadtan::ideal(1280, 960, 900.0);
  cam.dist[0] = -0.3;
  cam.dist[1] = 0.1;
  cam.dist[2] = 0.001;
  Scene scene;
  scene.background.a = 1.0;
  MarkerItem m = marker(0.7, 1.0, 0.2, 0.0);
  scene.markers = {m};
  REQUIRE(r.renderClean(scene, cam).ok());
  const MarkerTruth& t = r.truth()[0];
  REQUIRE(t.visible);
  // Left edge (TL -> BL) in the marker frame: x = -L/2, y from L/2 to -L/2. For each image row, the point
  // of that edge projecting to the row (bisection) gives the expected crossing.
  const double h = 0.35;
  auto projectEdge = [&](double s) {
    Point2 px;
    cam.project(m.T_C_M * Eigen::Vector3d(-h, h - 2 * h * s, 0.0), &px);
    return px;
  };
  double worst = 0.0, bow = 0.0;
  int rows = 0;
  const int y0 = static_cast<int>(std::ceil(std::min(t.corners[0].y, t.corners[3].y) + 20));
  const int y1 = static_cast<int>(std::floor(std::max(t.corners[0].y, t.corners[3].y) - 20));
  for (int y = y0; y <= y1; y += 7) {
    double lo = 0.0, hi = 1.0;
    const bool increasing = projectEdge(1.0).y > projectEdge(0.0).y;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((projectEdge(mid).y < y) == increasing)
        lo = mid;
      else
        hi = mid;
    }
    const double expected = projectEdge(0.5 * (lo + hi)).x;
    const double measured = edgeCrossing(r, true, y, expected);
    worst = std::max(worst, std::abs(measured - expected));
    // Distance from the straight chord between the projected corners: how much the edge bows.
    const double f = (y - t.corners[0].y) / (t.corners[3].y - t.corners[0].y);
    bow = std::max(bow, std::abs(expected - (t.corners[0].x + f * (t.corners[3].x - t.corners[0].x))));
    ++rows;
  }
  REQUIRE(rows > 20);
  CHECK(bow > 5.0);     // the distortion is strong enough to matter
  CHECK(worst < 0.01);  // and the rendered edge follows it
}

TEST_CASE("coded marker cells are rendered as the dictionary code", "[sim][renderer]") {
  Renderer r;
  REQUIRE(r.init({800, 800, 16}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(800, 800, 1000.0);
  for (DictionaryId dict_id :
       {DictionaryId::DICT_6X6_250, DictionaryId::DICT_APRILTAG_36h11, DictionaryId::DICT_4X4_50}) {
    const Dictionary& d = dictionary(dict_id);
    Scene scene;
    MarkerItem m = marker(0.4, 1.0, 0.0, 0.0);  // 400 px, axis-aligned
    m.dictionary = dict_id;
    m.id = d.marker_count - 1;
    scene.markers = {m};
    REQUIRE(r.renderClean(scene, cam).ok());
    const int g = d.marker_size + 2;
    const double cell = 400.0 / g;
    const Point2 tl = r.truth()[0].corners[0];
    std::uint64_t code = 0;
    bool border_black = true;
    for (int row = 0; row < g; ++row) {
      for (int col = 0; col < g; ++col) {
        const float v = clean(r, static_cast<int>(tl.x + (col + 0.5) * cell),
                              static_cast<int>(tl.y + (row + 0.5) * cell));
        const bool white = v > 0.5f;
        if (row == 0 || col == 0 || row == g - 1 || col == g - 1) {
          border_black = border_black && !white;
        } else {
          code = (code << 1) | (white ? 1u : 0u);
        }
      }
    }
    INFO(d.name);
    CHECK(border_black);
    CHECK(code == d.codes[m.id]);
    // The quiet zone is white one cell beyond the border.
    CHECK(clean(r, static_cast<int>(tl.x - 0.5 * cell), static_cast<int>(tl.y + 0.5 * cell * g)) > 0.99f);
  }
}

TEST_CASE("dot markers have k dots of the documented size", "[sim][renderer]") {
  Point2 c[kMaxDots];
  for (int k = 1; k <= kMaxDots; ++k) {
    REQUIRE(dotLayout(k, c) == k);
    for (int i = 0; i < k; ++i) {
      // Inside the white interior with a gap to the frame.
      CHECK(std::abs(c[i].x) + kDotRadius < 0.5 - kDotFrameWidth - 0.09);
      CHECK(std::abs(c[i].y) + kDotRadius < 0.5 - kDotFrameWidth - 0.09);
      for (int j = 0; j < i; ++j) CHECK(std::hypot(c[i].x - c[j].x, c[i].y - c[j].y) >= kDotPitch - 1e-12);
    }
  }
  CHECK(dotLayout(0, c) == 0);
  CHECK(dotLayout(kMaxDots + 1, c) == 0);

  Renderer r;
  REQUIRE(r.init({800, 800, 16}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(800, 800, 1000.0);
  for (int k : {1, 5, 9}) {
    for (DotPolarity pol : {DotPolarity::kBlackDotsOnWhite, DotPolarity::kWhiteDotsOnBlack}) {
      MarkerItem m = marker(0.4, 1.0, 0.0, 0.0);  // L = 400 px
      m.style = MarkerStyle::kDots;
      m.id = k;
      m.dot_polarity = pol;
      Scene scene;
      scene.markers = {m};
      REQUIRE(r.renderClean(scene, cam).ok());
      // Darkness (or brightness) summed over the interior square = k dot areas.
      const double inner = 400.0 * (1 - 2 * kDotFrameWidth);
      const Point2 tl = r.truth()[0].inner_corners[0];
      CHECK(tl.x == Approx(399.5 - inner / 2).margin(1e-9));
      double mass = 0.0;
      for (int y = static_cast<int>(tl.y) + 2; y < static_cast<int>(tl.y + inner) - 1; ++y) {
        for (int x = static_cast<int>(tl.x) + 2; x < static_cast<int>(tl.x + inner) - 1; ++x) {
          const float v = clean(r, x, y);
          mass += pol == DotPolarity::kBlackDotsOnWhite ? 1.0 - v : v;
        }
      }
      const double dot_area = 3.14159265358979 * std::pow(kDotRadius * 400.0, 2);
      CHECK(mass == Approx(k * dot_area).epsilon(1e-4));
    }
  }
}

TEST_CASE("polygons, painter's order and truth flags", "[sim][renderer]") {
  Renderer r;
  REQUIRE(r.init({320, 240, 4}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(320, 240, 300.0);
  Scene scene;
  scene.background.a = 0.5;
  scene.polygon_vertices = {{10.0, 10.0}, {30.0, 10.0}, {30.0, 30.0}, {10.0, 30.0}};
  PolygonItem p;
  p.image_space = true;
  p.vertex_count = 4;
  p.reflectance = 0.0;
  scene.polygons = {p};
  SECTION("an image-space square is exact, pixels straddling its edges half covered") {
    REQUIRE(r.renderClean(scene, cam).ok());
    CHECK(clean(r, 20, 20) == Approx(0.0).margin(1e-6));
    CHECK(clean(r, 10, 20) == Approx(0.25).margin(1e-6));  // half black over 0.5
    CHECK(clean(r, 10, 10) == Approx(0.375).margin(1e-6));
    CHECK(clean(r, 5, 5) == Approx(0.5).margin(1e-6));
  }
  SECTION("a marker behind the camera is skipped and reported not visible") {
    MarkerItem m = marker(0.1, -1.0, 0.0, 0.0);
    scene.markers = {m, marker(0.1, 1.0, 0.0, 0.0)};
    REQUIRE(r.renderClean(scene, cam).ok());
    CHECK(r.stats().items_skipped == 1);
    CHECK(r.stats().markers_drawn == 1);
    REQUIRE(r.truth().size() == 2);
    CHECK_FALSE(r.truth()[0].visible);
    CHECK(r.truth()[1].visible);
    CHECK(r.truth()[1].side_px == Approx(30.0).margin(1e-9));
    CHECK(r.truth()[1].view_angle_rad == Approx(0.0).margin(1e-9));
  }
  SECTION("truth beyond the limit is dropped and counted") {
    scene.markers.assign(6, marker(0.05, 1.0, 0.0, 0.0));
    REQUIRE(r.renderClean(scene, cam).ok());
    CHECK(r.truth().size() == 4);
    CHECK(r.stats().truth_dropped == 2);
  }
  SECTION("a camera larger than the limits is refused") {
    CHECK(r.renderClean(scene, PinholeRadtan::ideal(640, 480, 500.0)).code == StatusCode::kCapacityExceeded);
  }
}
