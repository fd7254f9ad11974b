// SPDX-License-Identifier: Apache-2.0
#include "sim/supersample.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "image/image_buffer.hpp"
#include "sim/renderer.hpp"
#include "sim/rng.hpp"
#include "sim/scene_builder.hpp"

using namespace fidpose;
using namespace fidpose;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// FNV-1a over the image bytes.
std::uint64_t checksum(const ImageBuffer& img) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (int y = 0; y < img.view().height; ++y) {
    const std::uint8_t* row = img.view().row(y);
    for (int x = 0; x < img.view().width; ++x) h = (h ^ row[x]) * 0x100000001b3ull;
  }
  return h;
}

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double normalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi); }
/// Antiderivative of the normal CDF: G(z) = z Phi(z) + phi(z).
double integratedCdf(double z) { return z * normalCdf(z) + normalPdf(z); }

/// (box * Gaussian(sigma) * unit step)(u): the value of a pixel whose centre lies at signed distance u from
/// a straight edge, the bright side at u > 0.
double edgeProfile(double u, double sigma) {
  return sigma * (integratedCdf((u + 0.5) / sigma) - integratedCdf((u - 0.5) / sigma));
}

struct EdgeDeviation {
  double rms = 0.0;      ///< RMS of (pixel value - model), grey levels
  double max_abs = 0.0;  ///< largest |pixel value - model|
  /// Largest max - min of the deviations within a 0.25 px bin of u: how much the value depends on more
  /// than u (the edge's sub-pixel phase and angle).
  double bin_spread = 0.0;
  int pixels = 0;
};

/// Noiseless straight edges (black 30, white 220) at random angles and sub-pixel phases rendered with
/// supersampling `k` and blur `sigma`: the deviation of the 8-bit pixel values within 2.5 px of the edge
/// from the model 30 + 190 edgeProfile(u).
EdgeDeviation edgeDeviation(int k, double sigma, int trials) {
  constexpr int kSize = 48;
  constexpr int kMargin = 8;  // away from the image border, where the blur replicates edge pixels
  constexpr int kBins = 20;   // 0.25 px bins over u in [-2.5, 2.5)
  Renderer r;
  REQUIRE(r.init({kSize, kSize, 1, k}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(kSize, kSize, 50.0);
  ImageBuffer img(kSize, kSize);
  RenderParams params;
  params.supersample = k;
  const SensorParams sensor{30.0, 220.0, sigma, 0.0};
  Rng rng(2024);
  EdgeDeviation d;
  double sum2 = 0.0;
  double bin_lo[kBins], bin_hi[kBins];
  std::fill(bin_lo, bin_lo + kBins, 1e9);
  std::fill(bin_hi, bin_hi + kBins, -1e9);
  for (int t = 0; t < trials; ++t) {
    const double theta = rng.uniform(0.0, 2.0 * kPi);
    const double nx = std::cos(theta), ny = std::sin(theta);  // edge normal, toward the bright side
    const double cx = 0.5 * kSize + rng.uniform(-1.0, 1.0), cy = 0.5 * kSize + rng.uniform(-1.0, 1.0);
    constexpr double kFar = 400.0;
    Scene scene;
    scene.background.a = 0.0;
    scene.polygon_vertices = {{cx - kFar * ny, cy + kFar * nx},
                              {cx - kFar * ny + kFar * nx, cy + kFar * nx + kFar * ny},
                              {cx + kFar * ny + kFar * nx, cy - kFar * nx + kFar * ny},
                              {cx + kFar * ny, cy - kFar * nx}};
    PolygonItem p;
    p.image_space = true;
    p.vertex_count = 4;
    p.reflectance = 1.0;
    scene.polygons = {p};
    REQUIRE(r.render(scene, cam, sensor, 0, img.mut(), params).ok());
    for (int y = kMargin; y < kSize - kMargin; ++y) {
      for (int x = kMargin; x < kSize - kMargin; ++x) {
        const double u = (x - cx) * nx + (y - cy) * ny;
        if (!(std::abs(u) < 2.5)) continue;
        const double v = img.view().at(x, y);
        const double dev = v - (30.0 + 190.0 * edgeProfile(u, sigma));
        sum2 += dev * dev;
        d.max_abs = std::max(d.max_abs, std::abs(dev));
        ++d.pixels;
        const int bin = std::clamp(static_cast<int>(std::floor((u + 2.5) * 4.0)), 0, kBins - 1);
        bin_lo[bin] = std::min(bin_lo[bin], dev);
        bin_hi[bin] = std::max(bin_hi[bin], dev);
      }
    }
  }
  d.rms = std::sqrt(sum2 / std::max(d.pixels, 1));
  for (int b = 0; b < kBins; ++b) d.bin_spread = std::max(d.bin_spread, bin_hi[b] - bin_lo[b]);
  return d;
}

}  // namespace

TEST_CASE("supersampled kernel: normalised, centred, variance of PSF * pixel box", "[sim][supersample]") {
  double taps[kMaxSupersampledTaps];
  int r = -1;
  SECTION("no blur is the plain box of the k sub-pixels") {
    REQUIRE(supersampledKernel(0.0, 4, taps, &r) == 4);
    CHECK(r == 0);
    for (int m = 0; m < 4; ++m) CHECK(taps[m] == Approx(0.25).margin(1e-15));
  }
  for (int k : {2, 3, 4, 8}) {
    for (double sigma : {0.6, 1.0, 2.5}) {
      const int n = supersampledKernel(sigma, k, taps, &r);
      INFO("k " << k << " sigma " << sigma);
      REQUIRE(n == 2 * r + k);
      REQUIRE(r == static_cast<int>(std::ceil(4.0 * sigma * k)));
      // Output pixel x takes sub-pixels k x - r + m; its centre is sub-pixel k x + (k - 1)/2.
      double sum = 0.0, mean = 0.0, var = 0.0;
      for (int m = 0; m < n; ++m) {
        const double off = (m - r - 0.5 * (k - 1)) / k;  // image pixels from the output pixel's centre
        sum += taps[m];
        mean += off * taps[m];
        var += off * off * taps[m];
        CHECK(taps[m] == Approx(taps[n - 1 - m]).margin(1e-15));
      }
      CHECK(sum == Approx(1.0).margin(1e-12));
      CHECK(mean == Approx(0.0).margin(1e-12));
      // sigma^2 + the k-point box's (1 - 1/k^2)/12; the sub-pixels' own box adds the missing 1/(12 k^2).
      // (k = 2, sigma = 0.6 has sigma k < 1.5: integrated taps of a narrowed Gaussian.)
      CHECK(var + 1.0 / (12.0 * k * k) == Approx(sigma * sigma + 1.0 / 12.0).epsilon(1e-3));
    }
  }
}

TEST_CASE("supersampled camera places sub-pixel centres on the image grid", "[sim][supersample]") {
  PinholeRadtan cam{640, 480, 700.0, 710.0, 321.3, 238.9, {-0.2, 0.05, 0.001, -0.002, 0, 0, 0, 0}};
  for (int k : {2, 3, 4}) {
    const PinholeRadtan fine = supersampledCamera(cam, k);
    CHECK(fine.width == 640 * k);
    CHECK(fine.height == 480 * k);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, -0.2, 1.0), Eigen::Vector3d(-0.4, 0.3, 1.3)}) {
      Point2 a, b;
      REQUIRE(cam.project(p, &a));
      REQUIRE(fine.project(p, &b));
      CHECK(b.x == Approx(toSubpixel(a.x, k)).margin(1e-9));
      CHECK(b.y == Approx(toSubpixel(a.y, k)).margin(1e-9));
    }
  }
}

TEST_CASE("supersampled edges follow box * Gaussian * step of the distance alone", "[sim][supersample]") {
  // Measured over the ~8700 pixels within 2.5 px of 48 edges, 8-bit values against the unrounded model
  // (rounding included), grey levels; "spread" is the largest max - min of the deviation in a 0.25 px bin:
  //   k = 4: RMS 0.27, max 0.83, spread 1.4 (the float image before rounding: RMS 0.06, max 0.49);
  //   k = 1: RMS 2.4,  max 7.5,  spread 8.6.
  constexpr double kSigma = 0.6;
  const EdgeDeviation fine = edgeDeviation(4, kSigma, 48);
  const EdgeDeviation plain = edgeDeviation(1, kSigma, 48);
  INFO("k=4: rms " << fine.rms << " max " << fine.max_abs << " bin spread " << fine.bin_spread << " of "
                   << fine.pixels << " px; k=1: rms " << plain.rms << " max " << plain.max_abs
                   << " bin spread " << plain.bin_spread);
  REQUIRE(fine.pixels > 3000);
  CHECK(fine.rms < 0.5);
  CHECK(fine.max_abs < 1.5);
  CHECK(plain.rms > 5.0 * fine.rms);
  CHECK(plain.bin_spread > 3.0 * fine.bin_spread);
}

TEST_CASE("supersampled render: clean image, truth, determinism, cache", "[sim][supersample]") {
  PinholeRadtan cam = PinholeRadtan::ideal(320, 240, 300.0);
  cam.dist[0] = -0.2;
  cam.dist[1] = 0.05;
  Renderer r1, r4;
  REQUIRE(r1.init({320, 240, 16}).ok());
  REQUIRE(r4.init({320, 240, 16, 4}).ok());
  Scene scene;
  RandomMarkerSceneParams mp;
  mp.count = 6;
  mp.side_px_max = 80.0;
  mp.background.a = 0.8;  // uniform: on a textured one, k = 1 composites a pixel's mean colours only
  REQUIRE(buildRandomMarkerScene(mp, cam, 3, &scene) >= 3);
  RenderParams p4;
  p4.supersample = 4;
  REQUIRE(r1.renderClean(scene, cam).ok());
  REQUIRE(r4.renderClean(scene, cam, p4).ok());
  CHECK(r4.supersample() == 4);

  SECTION("the clean image is the same area coverage, the truth identical") {
    float worst = 0.0f;
    for (int y = 0; y < 240; ++y) {
      for (int x = 0; x < 320; ++x) {
        const float a = r1.cleanData()[y * r1.cleanStride() + x];
        const float b = r4.cleanData()[y * r4.cleanStride() + x];
        worst = std::max(worst, std::abs(a - b));
      }
    }
    CHECK(worst < 1e-5f);  // float rounding: both are the exact area coverage of the same pieces
    REQUIRE(r1.truth().size() == r4.truth().size());
    for (std::size_t i = 0; i < r1.truth().size(); ++i) {
      for (int c = 0; c < 4; ++c) {
        CHECK(r4.truth()[i].corners[c].x == r1.truth()[i].corners[c].x);
        CHECK(r4.truth()[i].corners[c].y == r1.truth()[i].corners[c].y);
      }
    }
  }
  SECTION("deterministic by seed; re-noising reuses the cached blur") {
    ImageBuffer a(320, 240), b(320, 240);
    const SensorParams s{30.0, 220.0, 0.6, 2.0};
    const std::uint64_t blurs = r4.blurCount();
    REQUIRE(r4.applySensor(s, 11, a.mut()).ok());
    for (std::uint64_t seed = 12; seed < 20; ++seed) REQUIRE(r4.applySensor(s, seed, b.mut()).ok());
    CHECK(r4.blurCount() == blurs + 1);
    CHECK(checksum(a) != checksum(b));
    REQUIRE(r4.applySensor(s, 11, b.mut()).ok());
    CHECK(checksum(a) == checksum(b));
    // A new blur or a new clean render recomputes, and gives the same bytes as before.
    REQUIRE(r4.applySensor(SensorParams{30.0, 220.0, 1.2, 2.0}, 11, b.mut()).ok());
    REQUIRE(r4.applySensor(s, 11, b.mut()).ok());
    CHECK(r4.blurCount() == blurs + 3);
    CHECK(checksum(a) == checksum(b));
    REQUIRE(r4.renderClean(scene, cam, p4).ok());
    REQUIRE(r4.applySensor(s, 11, b.mut()).ok());
    CHECK(r4.blurCount() == blurs + 4);
    CHECK(checksum(a) == checksum(b));
  }
  SECTION("out-of-range factors are refused") {
    RenderParams bad;
    bad.supersample = 5;
    CHECK(r4.renderClean(scene, cam, bad).code == StatusCode::kCapacityExceeded);
    bad.supersample = 0;
    CHECK(r4.renderClean(scene, cam, bad).code == StatusCode::kInvalidArgument);
    CHECK(r1.renderClean(scene, cam, p4).code == StatusCode::kCapacityExceeded);
    Renderer r;
    CHECK(r.init({320, 240, 16, kMaxSupersample + 1}).code == StatusCode::kInvalidArgument);
    CHECK(r.init({320, 240, 16, 0}).code == StatusCode::kInvalidArgument);
  }
}

TEST_CASE("supersampled backgrounds average to the pixel-sampled ones", "[sim][supersample]") {
  Renderer r1, r3;
  REQUIRE(r1.init({200, 150, 1}).ok());
  REQUIRE(r3.init({200, 150, 1, 3}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(200, 150, 200.0);
  RenderParams p3;
  p3.supersample = 3;
  Scene scene;
  struct Case {
    BackgroundKind kind;
    float tolerance;
  };
  // Area-sampled kinds agree to float rounding; value noise is point-sampled at k = 1 (its 3 x 3 mean
  // differs by the texture's curvature over a pixel).
  for (const Case& c :
       {Case{BackgroundKind::kLinearGradient, 1e-5f}, Case{BackgroundKind::kCheckerboard, 1e-5f},
        Case{BackgroundKind::kValueNoise, 2e-2f}}) {
    scene.background = Background{};
    scene.background.kind = c.kind;
    scene.background.a = 0.5;
    scene.background.b = 0.3;
    scene.background.angle_rad = 0.7;
    scene.background.slope_per_px = 0.002;
    scene.background.cell_px = 9.3;
    scene.background.offset_px[0] = 0.37;
    scene.background.offset_px[1] = -2.1;
    scene.background.seed = 9;
    REQUIRE(r1.renderClean(scene, cam).ok());
    REQUIRE(r3.renderClean(scene, cam, p3).ok());
    float worst = 0.0f;
    for (int y = 0; y < 150; ++y) {
      for (int x = 0; x < 200; ++x) {
        worst = std::max(worst, std::abs(r1.cleanData()[y * r1.cleanStride() + x] -
                                         r3.cleanData()[y * r3.cleanStride() + x]));
      }
    }
    INFO("background " << static_cast<int>(c.kind));
    CHECK(worst < c.tolerance);
  }
}

TEST_CASE("supersampled corners agree with the ground truth", "[sim][supersample]") {
  // A rotated marker without quiet zone on white: along each outer edge, its crossing of a row or column
  // (from the clean image's dark mass across the edge) lies on the line between the true corners.
  Renderer r;
  REQUIRE(r.init({160, 160, 1, 4}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(160, 160, 200.0);
  RenderParams p;
  p.supersample = 4;
  MarkerItem m;
  m.side_m = 0.5;
  m.quiet_zone_cells = 0.0;
  m.id = 3;
  Eigen::Matrix3d facing;
  facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  m.T_C_M.linear() = facing * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.T_C_M.translation() = Eigen::Vector3d(0.013, -0.021, 1.0);
  Scene scene;
  scene.background.a = 1.0;
  scene.markers = {m};
  REQUIRE(r.renderClean(scene, cam, p).ok());
  const MarkerTruth& t = r.truth()[0];
  REQUIRE(t.visible);
  auto clean = [&](int x, int y) { return static_cast<double>(r.cleanData()[y * r.cleanStride() + x]); };
  for (int i = 0; i < 4; ++i) {
    const Point2 a = t.corners[i], b = t.corners[(i + 1) % 4];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double ex = (b.x - a.x) / len, ey = (b.y - a.y) / len;
    for (double f = 0.2; f < 0.85; f += 0.15) {
      const double px = a.x + f * (b.x - a.x), py = a.y + f * (b.y - a.y);
      // Along a row for a mostly vertical edge, else a column; the 7-px window stays in the black border.
      const bool row = std::abs(ey) > std::abs(ex);
      const int line = static_cast<int>(std::lround(row ? py : px));
      const double along = row ? px + (line - py) * ex / ey : py + (line - px) * ey / ex;
      const int s = static_cast<int>(std::floor(along)) - 3;
      double dark = 0.0;
      for (int j = s; j <= s + 6; ++j) dark += 1.0 - (row ? clean(j, line) : clean(line, j));
      const bool dark_first = (row ? clean(s, line) : clean(line, s)) < 0.5;
      const double measured = dark_first ? (s - 0.5) + dark : (s + 6.5) - dark;
      INFO("edge " << i << " at " << f);
      CHECK(measured == Approx(along).margin(1e-3));
    }
  }
}

TEST_CASE("without supersampling the output is unchanged", "[sim][supersample]") {
  // FNV-1a checksums of frames taken before supersampling was added (same scenes, sensors and seeds), on
  // x86-64. Floating point is not bit-identical across architectures (libm, fused multiply-add), so
  // elsewhere the test checks only that the same frame renders to the same bytes twice.
#if defined(__x86_64__)
  constexpr bool kExactChecksums = true;
#else
  constexpr bool kExactChecksums = false;
  WARN("exact checksums were recorded on x86-64: on this architecture only determinism is checked");
#endif
  struct Expected {
    int frame;
    double blur;
    std::uint64_t sum;
  };
  const Expected expected[] = {
      {0, 0.0, 0xf3e98d2417357367ull}, {0, 0.6, 0x1ce7e70a999f3b86ull}, {0, 1.7, 0x2c7b058237b081cbull},
      {1, 0.0, 0x98dab6f4df274e41ull}, {1, 0.6, 0xe3edbb357a443dd7ull}, {1, 1.7, 0xd3d662309790ae76ull},
      {2, 0.0, 0x4995ac7c5d25686eull}, {2, 0.6, 0x6954aa295b22de76ull}, {2, 1.7, 0xab27f0adcc7d58fcull},
      {3, 0.0, 0x990991e9f23c4c25ull}, {3, 0.6, 0xcde2ff20ca55f5a1ull}, {3, 1.7, 0xf3817491c8300d5full},
      {4, 0.0, 0x618a313ac06924b3ull}, {4, 0.6, 0x1450989f3676aa6dull}, {4, 1.7, 0x1c381d1b19733abcull},
      {5, 0.0, 0x4f8f36bd8549843cull}, {5, 0.6, 0x04df188e99803564ull}, {5, 1.7, 0x6b537487f988b55eull},
      {6, 0.0, 0x311d159bdef55615ull}, {6, 0.6, 0x90914958f2e8f2a4ull}, {6, 1.7, 0x9cd04c00dae4b7c8ull},
      {7, 0.0, 0xf86e9c1e62d9f258ull}, {7, 0.6, 0x43c15c0a98d900d3ull}, {7, 1.7, 0xb20d848361b747efull},
  };
  Renderer r;
  REQUIRE(r.init({640, 480, 32}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(640, 480, 600.0);
  PinholeRadtan dcam = cam;
  dcam.dist[0] = -0.2;
  dcam.dist[1] = 0.05;
  dcam.dist[2] = 0.001;
  ImageBuffer img(640, 480);
  Scene scene;
  int next = 0;
  for (int frame = 0; frame < 8; ++frame) {
    const PinholeRadtan& c = frame % 2 ? dcam : cam;
    if (frame < 4) {
      RandomMarkerSceneParams p;
      p.style = frame == 2 ? MarkerStyle::kDots : MarkerStyle::kCoded;
      buildRandomMarkerScene(p, c, 10 + frame, &scene);
    } else {
      buildClutterScene(ClutterSceneParams{}, c, 20 + frame, &scene);
    }
    REQUIRE(r.renderClean(scene, c).ok());
    for (double blur : {0.0, 0.6, 1.7}) {
      REQUIRE(r.applySensor(SensorParams{30, 220, blur, frame % 3 == 0 ? 2.0 : 0.0}, 5, img.mut()).ok());
      const Expected& e = expected[next++];
      INFO("frame " << e.frame << " blur " << e.blur);
      if (kExactChecksums) {
        CHECK(checksum(img) == e.sum);
      } else {
        const std::uint64_t first = checksum(img);
        REQUIRE(r.applySensor(SensorParams{30, 220, blur, frame % 3 == 0 ? 2.0 : 0.0}, 5, img.mut()).ok());
        CHECK(checksum(img) == first);
      }
    }
  }
}
