// SPDX-License-Identifier: Apache-2.0
#include "sim/sensor.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "image/image_buffer.hpp"
#include "sim/gaussian_stream.hpp"
#include "sim/renderer.hpp"
#include "sim/rng.hpp"
#include "sim/scene_builder.hpp"

using namespace fidpose;
using namespace fidpose;

namespace {

/// Mean and variance of the grey values of `img`.
struct Moments {
  double mean = 0.0;
  double var = 0.0;
};

Moments moments(const ImageBuffer& img) {
  double s1 = 0.0, s2 = 0.0;
  const ImageView v = img.view();
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const double g = v.at(x, y);
      s1 += g;
      s2 += g * g;
    }
  }
  const double n = static_cast<double>(v.width) * v.height;
  return {s1 / n, s2 / n - (s1 / n) * (s1 / n)};
}

bool sameBytes(const ImageBuffer& a, const ImageBuffer& b) {
  for (int y = 0; y < a.view().height; ++y) {
    if (!std::equal(a.view().row(y), a.view().row(y) + a.view().width, b.view().row(y))) return false;
  }
  return true;
}

bool contains(const Status& s, const char* what) {
  return s.detail != nullptr && std::string(s.detail).find(what) != std::string::npos;
}

/// The blur as separableBlur computed it originally: per pixel, the horizontal sum from 0 over the taps
/// in order with replicated edges, then the vertical sum from the first tap's product.
void referenceBlur(const float* src, int w, int h, int stride, double sigma, float* dst) {
  double taps[2 * kMaxBlurRadius + 1];
  const int r = gaussianKernel(sigma, taps);
  float k[2 * kMaxBlurRadius + 1];
  for (int i = 0; i <= 2 * r; ++i) k[i] = static_cast<float>(taps[i]);
  std::vector<float> tmp(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float s = 0.0f;
      for (int i = -r; i <= r; ++i) s += k[i + r] * src[y * stride + std::clamp(x + i, 0, w - 1)];
      tmp[y * w + x] = s;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float s = k[0] * tmp[std::clamp(y - r, 0, h - 1) * w + x];
      for (int i = -r + 1; i <= r; ++i) s += k[i + r] * tmp[std::clamp(y + i, 0, h - 1) * w + x];
      dst[y * stride + x] = s;
    }
  }
}

/// The sensor step as the renderer computed it before the photon, full-well and vignetting terms
/// existed: levels on the (blurred) clean image, one Rng::gaussian per pixel, rounding and clamping.
void oldSensor(const Renderer& r, const SensorParams& s, std::uint64_t seed, ImageBuffer* out) {
  const int w = r.width(), h = r.height(), stride = r.cleanStride();
  std::vector<float> blurred(static_cast<std::size_t>(stride) * h);
  const float* src = r.cleanData();
  if (s.blur_sigma_px > 0.0) {
    referenceBlur(r.cleanData(), w, h, stride, s.blur_sigma_px, blurred.data());
    src = blurred.data();
  }
  const auto offset = static_cast<float>(s.black_level + 0.5);
  const auto gain = static_cast<float>(s.white_level - s.black_level);
  const auto sigma = static_cast<float>(s.noise_sigma);
  Rng rng(seed);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float g = offset + gain * src[y * stride + x];
      if (s.noise_sigma > 0.0) g += sigma * static_cast<float>(rng.gaussian());
      out->mut().row(y)[x] = static_cast<std::uint8_t>(std::clamp(g, 0.0f, 255.0f));
    }
  }
}

/// A uniform field of reflectance `a`.
Scene flatField(double a) {
  Scene scene;
  scene.background.a = a;
  return scene;
}

/// A coded marker facing the camera, centred at camera-frame (x, y, z).
MarkerItem facingMarker(double x, double y, double z) {
  MarkerItem m;
  m.id = 3;
  m.side_m = 0.1;
  m.T_C_M.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix();
  m.T_C_M.translation() = Eigen::Vector3d(x, y, z);
  return m;
}

}  // namespace

TEST_CASE("the gaussian stream is the generator's normal sequence bit for bit", "[sim][sensor]") {
  for (std::uint64_t seed : {0ull, 1ull, 12345ull, ~0ull}) {
    Rng rng(seed);
    GaussianStream stream(seed);
    std::vector<float> block(1283);
    int mismatches = 0;
    int tails = 0;
    // Blocks of changing length, so the state carries over block ends at every phase.
    for (int b = 0; b < 800; ++b) {
      const int n = 1 + (b * 37) % 1283;
      stream.fill(block.data(), n);
      for (int i = 0; i < n; ++i) {
        const double g = rng.gaussian();
        mismatches += static_cast<float>(g) != block[i];
        tails += std::abs(g) > 3.442619855899;  // beyond the ziggurat's base: the slow tail path
      }
    }
    for (int i = 0; i < 10000; ++i) mismatches += rng.gaussian() != stream.next();
    INFO("seed " << seed);
    CHECK(mismatches == 0);
    CHECK(tails > 100);
  }
}

TEST_CASE("default sensor parameters give the bytes of the levels blur and read noise model",
          "[sim][sensor]") {
  Renderer r;
  REQUIRE(r.init({640, 480, 16, 2}).ok());
  PinholeRadtan cam = PinholeRadtan::ideal(640, 480, 520.0);
  cam.dist[0] = -0.05;
  Scene scene;
  RandomMarkerSceneParams p;
  p.count = 6;
  p.side_px_max = 120.0;
  REQUIRE(buildRandomMarkerScene(p, cam, 4, &scene) > 0);
  ImageBuffer img(640, 480), ref(640, 480);
  const SensorParams old_style[] = {{},
                                    {30, 220, 0.6, 2.0},
                                    {30, 220, 0.0, 2.0},
                                    {0, 255, 1.5, 6.0},
                                    {10, 250, 2.5, 0.0},
                                    {30, 220, 9.0, 1.0}};
  for (int k : {1, 2}) {
    RenderParams rp;
    rp.supersample = k;
    REQUIRE(r.renderClean(scene, cam, rp).ok());
    for (const SensorParams& s : old_style) {
      if (k == 2 && s.blur_sigma_px > 0.0) continue;  // the supersampled blur is not the reference's
      for (std::uint64_t seed : {1ull, 77ull}) {
        INFO("k " << k << " blur " << s.blur_sigma_px << " noise " << s.noise_sigma << " seed " << seed);
        REQUIRE(r.applySensor(s, seed, img.mut()).ok());
        oldSensor(r, s, seed, &ref);
        CHECK(sameBytes(img, ref));
      }
    }
  }
  SECTION("the new members at their defaults change nothing") {
    REQUIRE(r.renderClean(scene, cam).ok());
    SensorParams spelled_out{30, 220, 0.6, 2.0};
    spelled_out.gain_e_per_dn = 0.0;
    spelled_out.full_well_e = 0.0;
    spelled_out.vignetting_cos4 = false;
    spelled_out.vignetting_v2 = 0.0;
    spelled_out.vignetting_v4 = 0.0;
    REQUIRE(r.applySensor(spelled_out, 9, img.mut()).ok());
    oldSensor(r, SensorParams{30, 220, 0.6, 2.0}, 9, &ref);
    CHECK(sameBytes(img, ref));
  }
}

TEST_CASE("flat fields have the variance of read plus shot noise", "[sim][sensor]") {
  Renderer r;
  REQUIRE(r.init({256, 256, 1}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(256, 256, 300.0);
  ImageBuffer img(256, 256);
  SensorParams s;
  s.black_level = 10.0;
  s.white_level = 230.0;
  constexpr double kQuantisation = 1.0 / 12.0;  // the rounding to integers
  struct Case {
    const char* name;
    double read, gain, blur;
  };
  const Case cases[] = {{"read noise only", 2.0, 0.0, 0.0},
                        {"shot noise only", 0.0, 4.0, 0.0},
                        {"read and shot noise", 1.5, 4.0, 0.0},
                        {"read and shot noise, blurred", 1.5, 2.5, 0.8}};
  for (const Case& c : cases) {
    s.noise_sigma = c.read;
    s.gain_e_per_dn = c.gain;
    s.blur_sigma_px = c.blur;
    std::uint64_t seed = 100;
    for (double a : {0.1, 0.35, 0.6, 0.85}) {
      REQUIRE(r.renderClean(flatField(a), cam).ok());
      REQUIRE(r.applySensor(s, ++seed, img.mut()).ok());
      const double signal = 220.0 * a;  // grey levels above black
      const double model = c.read * c.read + (c.gain > 0.0 ? signal / c.gain : 0.0) + kQuantisation;
      const Moments m = moments(img);
      INFO(c.name << ", reflectance " << a << ": variance " << m.var << ", model " << model);
      // 65536 pixels: the variance's relative standard error is sqrt(2 / n) = 0.55 %.
      CHECK(m.var == Approx(model).epsilon(0.03));
      CHECK(m.mean == Approx(10.0 + signal).margin(0.1));
    }
  }
}

TEST_CASE("the full well clips the signal at its level", "[sim][sensor]") {
  Renderer r;
  REQUIRE(r.init({256, 256, 1}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(256, 256, 300.0);
  ImageBuffer img(256, 256), unclipped(256, 256);
  SensorParams s;
  s.black_level = 10.0;
  s.white_level = 230.0;
  s.noise_sigma = 1.5;
  s.gain_e_per_dn = 4.0;
  s.full_well_e = 400.0;  // 100 grey levels above black: level 110
  auto count = [&](int level) {
    int n = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) n += img.view().at(x, y) == level;
    return n;
  };
  SECTION("far above the full well every pixel reads its level") {
    REQUIRE(r.renderClean(flatField(0.85), cam).ok());
    REQUIRE(r.applySensor(s, 3, img.mut()).ok());
    CHECK(count(110) == 256 * 256);
  }
  SECTION("at the full well about half the pixels clip and none exceed it") {
    REQUIRE(r.renderClean(flatField(100.0 / 220.0), cam).ok());
    REQUIRE(r.applySensor(s, 4, img.mut()).ok());
    int above = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) above += img.view().at(x, y) > 110;
    CHECK(above == 0);
    // Clipped: noise >= 0; plus those rounding to 110 from below, noise in [-1/2, 0): P(noise >= -1/2) =
    // Phi(0.5 / sqrt(1.5^2 + 100 / 4)) = 0.538.
    CHECK(count(110) == Approx(0.538 * 256 * 256).epsilon(0.02));
  }
  SECTION("far below the full well nothing changes") {
    REQUIRE(r.renderClean(flatField(0.1), cam).ok());
    REQUIRE(r.applySensor(s, 5, img.mut()).ok());
    SensorParams no_well = s;
    no_well.full_well_e = 0.0;
    REQUIRE(r.applySensor(no_well, 5, unclipped.mut()).ok());
    CHECK(sameBytes(img, unclipped));
  }
}

TEST_CASE("vignetting scales a white field by the cos4 law and the polynomial", "[sim][sensor]") {
  Renderer r;
  REQUIRE(r.init({640, 480, 1, 2}).ok());
  PinholeRadtan cam = PinholeRadtan::ideal(640, 480, 400.0);
  cam.fy = 360.0;  // unequal focal lengths: rho^2 scales each axis by its own
  cam.cx = 260.0;  // principal point off the centre
  cam.cy = 200.0;
  ImageBuffer img(640, 480), fine(640, 480);
  SensorParams s;
  s.black_level = 0.0;
  s.white_level = 250.0;
  struct Case {
    bool cos4;
    double v2, v4;
  };
  const Case cases[] = {{true, 0.0, 0.0}, {false, -0.2, 0.05}, {true, 0.15, -0.04}};
  const int pixels[][2] = {{260, 200}, {0, 0}, {639, 479}, {0, 240}, {320, 0}, {100, 400}, {600, 150}};
  for (const Case& c : cases) {
    s.vignetting_cos4 = c.cos4;
    s.vignetting_v2 = c.v2;
    s.vignetting_v4 = c.v4;
    REQUIRE(r.renderClean(flatField(1.0), cam).ok());
    REQUIRE(r.applySensor(s, 0, img.mut()).ok());
    for (const auto& p : pixels) {
      const double du = (p[0] - cam.cx) / cam.fx;
      const double dv = (p[1] - cam.cy) / cam.fy;
      const double rho2 = du * du + dv * dv;
      const double v =
          (c.cos4 ? 1.0 / ((1.0 + rho2) * (1.0 + rho2)) : 1.0) * (1.0 + c.v2 * rho2 + c.v4 * rho2 * rho2);
      CHECK(vignettingFactor(s, rho2) == Approx(v).epsilon(1e-14));
      INFO("cos4 " << c.cos4 << " v2 " << c.v2 << " v4 " << c.v4 << " pixel " << p[0] << "," << p[1]);
      CHECK(std::abs(img.view().at(p[0], p[1]) - 250.0 * v) <= 0.5 + 1e-3);
    }
    CHECK(img.view().at(260, 200) == 250);
    // Supersampled, the white field's pixels are the same, and so is their vignetting.
    RenderParams rp;
    rp.supersample = 2;
    REQUIRE(r.renderClean(flatField(1.0), cam, rp).ok());
    REQUIRE(r.applySensor(s, 0, fine.mut()).ok());
    CHECK(sameBytes(img, fine));
  }
}

TEST_CASE("an exposure is the mean of its sub-exposures", "[sim][renderer][motion]") {
  constexpr int kSub = 5;
  Renderer r;
  REQUIRE(r.init({320, 240, 4, 2, 8}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(320, 240, 300.0);
  std::vector<Scene> subs(kSub);
  for (int i = 0; i < kSub; ++i) {
    subs[i].background.a = 0.7;
    subs[i].markers = {facingMarker(-0.03 + 0.015 * i, 0.01, 0.5)};  // uniform motion along x
  }
  const int w = 320, h = 240, stride = r.cleanStride();
  for (int k : {1, 2}) {
    RenderParams rp;
    rp.supersample = k;
    std::vector<double> mean(static_cast<std::size_t>(w) * h, 0.0);
    for (int i = 0; i < kSub; ++i) {
      REQUIRE(r.renderClean(subs[i], cam, rp).ok());
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) mean[y * w + x] += r.cleanData()[y * stride + x] / double(kSub);
    }
    REQUIRE(r.renderClean(subs[3], cam, rp).ok());
    const MarkerTruth truth3 = r.truth()[0];
    const std::vector<float> still(r.cleanData(), r.cleanData() + static_cast<std::size_t>(stride) * h);
    REQUIRE(r.renderCleanExposure(subs.data(), kSub, cam, rp, 3).ok());
    double worst = 0.0;
    int smeared = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double d = std::abs(r.cleanData()[y * stride + x] - mean[y * w + x]);
        worst = std::max(worst, d);
        smeared += std::abs(still[y * stride + x] - mean[y * w + x]) > 0.05;
      }
    }
    INFO("supersample " << k);
    CHECK(worst < 2e-6);
    CHECK(smeared > 2000);  // the mean is not the still frame: the marker's edges are smeared
    REQUIRE(r.truth().size() == 1);
    for (int c = 0; c < 4; ++c) {
      CHECK(r.truth()[0].corners[c].x == truth3.corners[c].x);
      CHECK(r.truth()[0].corners[c].y == truth3.corners[c].y);
    }
    CHECK(r.stats().markers_drawn == kSub);
  }
}

TEST_CASE("an exposure of one sub-exposure is renderClean bit for bit", "[sim][renderer][motion]") {
  Renderer r;
  REQUIRE(r.init({320, 240, 4, 2, 3}).ok());
  PinholeRadtan cam = PinholeRadtan::ideal(320, 240, 300.0);
  cam.dist[0] = -0.1;
  Scene scene;
  scene.background.kind = BackgroundKind::kValueNoise;
  scene.background.b = 0.2;
  scene.markers = {facingMarker(0.01, -0.02, 0.6)};
  std::vector<float> reference(static_cast<std::size_t>(r.cleanStride()) * 240);
  ImageBuffer a(320, 240), b(320, 240);
  const SensorParams s{30, 220, 0.7, 2.0};
  for (int k : {1, 2}) {
    RenderParams rp;
    rp.supersample = k;
    REQUIRE(r.renderClean(scene, cam, rp).ok());
    std::copy(r.cleanData(), r.cleanData() + reference.size(), reference.begin());
    const MarkerTruth t = r.truth()[0];
    REQUIRE(r.applySensor(s, 5, a.mut()).ok());
    REQUIRE(r.renderCleanExposure(&scene, 1, cam, rp, 0).ok());
    bool same = true;
    for (int y = 0; y < 240; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * r.cleanStride();
      same = same && std::memcmp(reference.data() + row, r.cleanData() + row, 320 * sizeof(float)) == 0;
    }
    CHECK(same);
    REQUIRE(r.truth().size() == 1);
    CHECK(std::memcmp(&t.corners, &r.truth()[0].corners, sizeof(t.corners)) == 0);
    REQUIRE(r.applySensor(s, 5, b.mut()).ok());
    CHECK(sameBytes(a, b));
  }
}

TEST_CASE("bad exposure and sensor arguments are refused with a reason", "[sim][renderer][motion]") {
  Renderer r;
  REQUIRE(r.init({160, 120, 4, 1, 4}).ok());
  const PinholeRadtan cam = PinholeRadtan::ideal(160, 120, 150.0);
  Scene subs[5];
  for (Scene& s : subs) s.background.a = 0.4;
  subs[0].background.a = 0.9;
  REQUIRE(r.renderClean(subs[0], cam).ok());
  const float before = r.cleanData()[0];
  const Status zero = r.renderCleanExposure(subs, 0, cam, {}, 0);
  CHECK(zero.code == StatusCode::kInvalidArgument);
  CHECK(contains(zero, "count"));
  const Status many = r.renderCleanExposure(subs, 5, cam, {}, 2);
  CHECK(many.code == StatusCode::kCapacityExceeded);
  CHECK(contains(many, "max_exposure_subframes"));
  for (int index : {-1, 3}) {
    const Status bad_index = r.renderCleanExposure(subs, 3, cam, {}, index);
    CHECK(bad_index.code == StatusCode::kInvalidArgument);
    CHECK(contains(bad_index, "truth_index"));
  }
  CHECK(r.renderCleanExposure(nullptr, 2, cam, {}, 0).code == StatusCode::kInvalidArgument);
  RenderParams too_fine;
  too_fine.supersample = 2;
  CHECK(r.renderCleanExposure(subs, 2, cam, too_fine, 0).code == StatusCode::kCapacityExceeded);
  CHECK(r.cleanData()[0] == before);  // the failed calls kept the last image
  Renderer single;
  REQUIRE(single.init({160, 120, 4}).ok());
  CHECK(single.renderCleanExposure(subs, 2, cam, {}, 0).code == StatusCode::kCapacityExceeded);
  CHECK(single.renderCleanExposure(subs, 1, cam, {}, 0).ok());
  RendererLimits no_frames{160, 120, 4, 1, 0};
  CHECK_FALSE(single.init(no_frames).ok());

  ImageBuffer img(160, 120);
  SensorParams s;
  s.gain_e_per_dn = -1.0;
  const Status gain = r.applySensor(s, 0, img.mut());
  CHECK(gain.code == StatusCode::kInvalidArgument);
  CHECK(contains(gain, "gain_e_per_dn"));
  s.gain_e_per_dn = 0.0;
  s.full_well_e = 1000.0;
  const Status well = r.applySensor(s, 0, img.mut());
  CHECK(well.code == StatusCode::kInvalidArgument);
  CHECK(contains(well, "full_well_e"));
  s.full_well_e = -5.0;
  s.gain_e_per_dn = 2.0;
  CHECK(contains(r.applySensor(s, 0, img.mut()), "full_well_e"));
  s.full_well_e = 0.0;
  s.vignetting_v2 = std::nan("");
  CHECK(contains(r.applySensor(s, 0, img.mut()), "vignetting"));
  s.vignetting_v2 = 0.0;
  CHECK(r.applySensor(s, 0, img.mut()).ok());
}
