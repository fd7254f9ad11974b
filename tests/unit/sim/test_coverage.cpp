// SPDX-License-Identifier: Apache-2.0
#include "sim/coverage_rasterizer.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using fidpose::CoverageRasterizer;
using fidpose::Point2;

namespace {

double shoelace(const std::vector<Point2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += fidpose::cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

/// Area of pixel (x, y)'s square on the side n.p <= d of a line, by clipping the square (independent of
/// the rasteriser).
double halfPlaneArea(int x, int y, Point2 n, double d) {
  std::vector<Point2> poly = {{x - 0.5, y - 0.5}, {x + 0.5, y - 0.5}, {x + 0.5, y + 0.5}, {x - 0.5, y + 0.5}};
  std::vector<Point2> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const double fa = fidpose::dot(n, a) - d, fb = fidpose::dot(n, b) - d;
    if (fa <= 0) out.push_back(a);
    if ((fa < 0) != (fb < 0) && fa != fb) out.push_back(a + (fa / (fa - fb)) * (b - a));
  }
  return out.size() < 3 ? 0.0 : std::abs(shoelace(out));
}

std::vector<double> rasterise(CoverageRasterizer& r, const std::vector<Point2>& poly, int w, int h) {
  std::vector<double> cov(static_cast<std::size_t>(w * h), 0.0);
  for (std::size_t i = 0; i < poly.size(); ++i) r.addSegment(poly[i], poly[(i + 1) % poly.size()], 1.0, 2.0);
  r.resolve([&](int x, int y, double c0, double c1) {
    cov[static_cast<std::size_t>(y * w + x)] += c0;
    CHECK(c1 == Approx(2.0 * c0).margin(1e-12));
  });
  return cov;
}

}  // namespace

TEST_CASE("coverage of a polygon sums to its area and lies in [0, 1]", "[sim][coverage]") {
  constexpr int kW = 200, kH = 150;
  CoverageRasterizer r;
  r.init(kW, kH);
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    // A random star-shaped simple polygon fully inside the image, either orientation.
    const int n = 3 + static_cast<int>(uni(gen) * 20);
    const Point2 c{20 + uni(gen) * 160, 20 + uni(gen) * 110};
    std::vector<double> angles(static_cast<std::size_t>(n));
    for (double& a : angles) a = uni(gen) * 6.283185307179586;
    std::sort(angles.begin(), angles.end());
    std::vector<Point2> poly;
    for (double a : angles) {
      const double rad = 0.5 + uni(gen) * 18.0;
      poly.push_back({c.x + rad * std::cos(a), c.y + rad * std::sin(a)});
    }
    if (trial % 2 == 1) std::reverse(poly.begin(), poly.end());
    const double area = shoelace(poly);
    const std::vector<double> cov = rasterise(r, poly, kW, kH);
    double sum = 0.0;
    for (double v : cov) {
      sum += v;
      REQUIRE(std::abs(v) <= 1.0 + 1e-9);
    }
    CHECK(sum == Approx(area).margin(1e-6));
  }
}

TEST_CASE("coverage of a half-plane edge matches the exact per-pixel area", "[sim][coverage]") {
  constexpr int kW = 64, kH = 48;
  CoverageRasterizer r;
  r.init(kW, kH);
  for (double angle : {0.0, 0.3, 1.0, 1.5707963267948966, 2.2, 3.0, 4.0, 5.5}) {
    const Point2 n{std::cos(angle), std::sin(angle)};
    const double d = n.x * 31.3 + n.y * 22.7;  // the line passes through (31.3, 22.7)
    const Point2 t{-n.y, n.x};
    const Point2 p0{31.3, 22.7};
    // The half-plane n.p <= d as a huge quad (clipped to the image by the rasteriser).
    std::vector<Point2> poly = {p0 + 1e4 * t, p0 + 1e4 * t - 2e4 * n, p0 - 1e4 * t - 2e4 * n, p0 - 1e4 * t};
    if (shoelace(poly) < 0) std::reverse(poly.begin(), poly.end());
    const std::vector<double> cov = rasterise(r, poly, kW, kH);
    double worst = 0.0;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        worst =
            std::max(worst, std::abs(cov[static_cast<std::size_t>(y * kW + x)] - halfPlaneArea(x, y, n, d)));
      }
    }
    INFO("angle " << angle);
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("coverage is clipped exactly at the image border", "[sim][coverage]") {
  constexpr int kW = 50, kH = 40;
  CoverageRasterizer r;
  r.init(100, 100);
  r.setSize(kW, kH);
  SECTION("a square sticking out on every side covers the image exactly once") {
    const std::vector<Point2> poly = {{-30.2, -17.9}, {80.3, -17.9}, {80.3, 70.1}, {-30.2, 70.1}};
    const std::vector<double> cov = rasterise(r, poly, kW, kH);
    for (double v : cov) CHECK(v == Approx(1.0).margin(1e-12));
  }
  SECTION("a square over the top-left corner covers its part inside the image") {
    const std::vector<Point2> poly = {{-10.0, -10.0}, {10.25, -10.0}, {10.25, 5.75}, {-10.0, 5.75}};
    const std::vector<double> cov = rasterise(r, poly, kW, kH);
    double sum = 0.0;
    for (double v : cov) sum += v;
    CHECK(sum == Approx((10.25 + 0.5) * (5.75 + 0.5)).margin(1e-9));
  }
}
