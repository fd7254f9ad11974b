// SPDX-License-Identifier: Apache-2.0
#include "sim/rng.hpp"
#include "sim/sensor.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "image/image_buffer.hpp"
#include "sim/gaussian_stream.hpp"
#include "sim/renderer.hpp"

using namespace fidpose;
using namespace fidpose;

TEST_CASE("the generator is deterministic by seed and its samples have the right moments", "[sim][rng]") {
  Rng a(123), b(123), c(124);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t va = a.next();
    CHECK(va == b.next());
    differs = differs || va != c.next();
  }
  CHECK(differs);
  SECTION("uniform and bounded integers") {
    Rng r(5);
    double sum = 0.0;
    int counts[7] = {};
    constexpr int kN = 700000;
    for (int i = 0; i < kN; ++i) {
      const double u = r.uniform();
      REQUIRE(u >= 0.0);
      REQUIRE(u < 1.0);
      sum += u;
      ++counts[r.below(7)];
    }
    CHECK(sum / kN == Approx(0.5).margin(2e-3));
    for (int k : counts) CHECK(k == Approx(kN / 7.0).epsilon(0.02));
  }
  SECTION("gaussian: mean 0, variance 1, tails") {
    Rng r(99);
    constexpr int kN = 2000000;
    double s1 = 0, s2 = 0, s4 = 0;
    int beyond3 = 0;
    for (int i = 0; i < kN; ++i) {
      const double g = r.gaussian();
      s1 += g;
      s2 += g * g;
      s4 += g * g * g * g;
      beyond3 += std::abs(g) > 3.0;
    }
    CHECK(s1 / kN == Approx(0.0).margin(3e-3));
    CHECK(s2 / kN == Approx(1.0).margin(4e-3));
    CHECK(s4 / kN == Approx(3.0).margin(0.03));                     // kurtosis of a normal
    CHECK(beyond3 / double(kN) == Approx(0.0026998).margin(3e-4));  // P(|g| > 3)
  }
}

TEST_CASE("the generator draws the sequences it always drew", "[sim][rng]") {
  // Pinned before its xoshiro256** and SplitMix64 moved to core/random.hpp: the scenes, the renderer's
  // noise and the statistics of the tests with fixed seeds are drawn from these.
  Rng r(42);
  const std::uint64_t bits[] = {0x15780B2E0C2EC716ull, 0x6104D9866D113A7Eull, 0xAE17533239E499A1ull};
  for (std::uint64_t e : bits) CHECK(r.next() == e);
  Rng b(0);
  for (std::uint32_t e : {601u, 747u, 103u, 416u, 732u}) CHECK(b.below(1000) == e);
  // The normals go through exp and log (the ziggurat's tables): equal to the last bits on one platform,
  // close to them on any.
  Rng g(42);
  for (double e : {-1.8598715145482621, -0.087829219266083058, 0.72238236985461057, 1.7039818039036101,
                   1.0139326901173653})
    CHECK(g.gaussian() == Approx(e).epsilon(1e-12));
  GaussianStream stream(42);
  float block[3];
  stream.fill(block, 3);
  CHECK(block[0] == Approx(-1.85987151).epsilon(1e-7));
  CHECK(block[1] == Approx(-0.0878292173).epsilon(1e-7));
  CHECK(block[2] == Approx(0.722382367).epsilon(1e-7));
}

TEST_CASE("the blur kernel is normalised and has the Gaussian's variance", "[sim][sensor]") {
  double taps[2 * kMaxBlurRadius + 1];
  CHECK(gaussianKernel(0.0, taps) == 0);
  CHECK(taps[0] == 1.0);
  for (double sigma : {0.3, 0.6, 1.0, 2.5, 7.0}) {
    const int r = gaussianKernel(sigma, taps);
    REQUIRE(r >= 1);
    double sum = 0.0, var = 0.0;
    for (int k = -r; k <= r; ++k) {
      sum += taps[k + r];
      var += k * k * taps[k + r];
      CHECK(taps[k + r] == Approx(taps[r - k]).margin(1e-15));
    }
    INFO("sigma " << sigma);
    CHECK(sum == Approx(1.0).margin(1e-12));
    // Integrating the density over each pixel adds the box's variance 1/12 (once the Gaussian is wider
    // than a pixel; narrower kernels are dominated by the binning).
    if (sigma >= 0.6) CHECK(var == Approx(sigma * sigma + 1.0 / 12.0).epsilon(0.02));
  }
}

TEST_CASE("sensor: levels, noise statistics, blur, determinism", "[sim][sensor]") {
  Renderer r;
  REQUIRE(r.init({640, 480, 4}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(640, 480, 500.0);
  Scene scene;
  scene.background.a = 0.5;
  REQUIRE(r.renderClean(scene, cam).ok());
  ImageBuffer img(640, 480), img2(640, 480);
  SensorParams s;  // black 30, white 220 -> 125
  SECTION("without noise every pixel is the level of its reflectance") {
    REQUIRE(r.applySensor(s, 1, img.mut()).ok());
    for (int y = 0; y < 480; y += 37) CHECK(img.view().at(100, y) == 125);
  }
  SECTION("noise std matches sigma (with the rounding's 1/12) and is deterministic by seed") {
    s.noise_sigma = 2.0;
    s.blur_sigma_px = 0.6;
    REQUIRE(r.applySensor(s, 7, img.mut()).ok());
    double s1 = 0, s2 = 0;
    for (int y = 0; y < 480; ++y) {
      for (int x = 0; x < 640; ++x) {
        const double v = img.view().at(x, y);
        s1 += v, s2 += v * v;
      }
    }
    const double n = 640.0 * 480.0;
    const double mean = s1 / n;
    const double sd = std::sqrt(s2 / n - mean * mean);
    CHECK(mean == Approx(125.0).margin(0.02));
    CHECK(sd == Approx(std::sqrt(4.0 + 1.0 / 12.0)).epsilon(0.01));
    REQUIRE(r.applySensor(s, 7, img2.mut()).ok());
    bool same = true;
    for (int y = 0; y < 480; ++y)
      same = same && std::equal(img.view().row(y), img.view().row(y) + 640, img2.view().row(y));
    CHECK(same);
    REQUIRE(r.applySensor(s, 8, img2.mut()).ok());
    int differing = 0;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) differing += img.view().at(x, y) != img2.view().at(x, y);
    CHECK(differing > 640 * 480 / 2);
  }
  SECTION("blur spreads a step edge symmetrically") {
    scene.polygon_vertices = {{319.5, -10.0}, {700.0, -10.0}, {700.0, 500.0}, {319.5, 500.0}};
    PolygonItem p;
    p.image_space = true;
    p.vertex_count = 4;
    p.reflectance = 1.0;
    scene.polygons = {p};
    scene.background.a = 0.0;
    REQUIRE(r.renderClean(scene, cam).ok());
    s.blur_sigma_px = 1.5;
    REQUIRE(r.applySensor(s, 0, img.mut()).ok());
    // Edge at x = 319.5: pixels k to the right and k+1 to the left mirror each other about the mid level.
    for (int k = 0; k < 6; ++k) {
      CHECK(int(img.view().at(320 + k, 200)) + int(img.view().at(319 - k, 200)) == Approx(250).margin(1));
    }
    CHECK(img.view().at(300, 200) == 30);
    CHECK(img.view().at(340, 200) == 220);
  }
  SECTION("bad sensor parameters and sizes are refused") {
    s.noise_sigma = -1.0;
    CHECK_FALSE(r.applySensor(s, 0, img.mut()).ok());
    ImageBuffer small(10, 10);
    CHECK_FALSE(r.applySensor(SensorParams{}, 0, small.mut()).ok());
  }
}
