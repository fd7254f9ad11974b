// SPDX-License-Identifier: Apache-2.0
// The reported uncertainty on images formed independently of src/sim (chain_trials.hpp): a matrix of
// imaging conditions, each over single markers and boards at a fresh random pose per trial.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <opencv2/imgproc.hpp>

#include <catch2/catch.hpp>

#include "chain_opencv.hpp"
#include "chain_trials.hpp"
#include "detect/corner_refine.hpp"
#include "support/render_fixture.hpp"

using namespace fidpose;

namespace {

std::vector<test::ChainCondition> conditions() {
  std::vector<test::ChainCondition> out;
  out.push_back(test::baseCondition("gaussian psf 0.6 px before sampling"));
  {
    auto c = test::baseCondition("gaussian blur 0.8 px after sampling");
    c.optics.gauss_sigma_px = 0.25;
    c.dev.digital_blur_sigma_px = 0.8;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("defocus disc radius 1.2 px");
    c.optics.gauss_sigma_px = 0.3;
    c.optics.defocus_radius_px = 1.2;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("core 0.5 px + 15 % halo of 4 px");
    c.optics.gauss_sigma_px = 0.5;
    c.optics.halo_fraction = 0.15;
    c.optics.halo_sigma_px = 4.0;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("motion blur 2.5 px");
    c.optics.gauss_sigma_px = 0.4;
    c.optics.motion_px = 2.5;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("unsharp mask 1.0 at 1 px");
    c.dev.sharpen_amount = 1.0;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("bilateral denoise, noise 4");
    c.dev.read_noise_grey = 4.0;
    c.dev.denoise_strength = 12.0;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("bayer mosaic + demosaic");
    c.dev.bayer = true;
    out.push_back(c);
  }
  for (int q : {95, 90, 75}) {
    auto c = test::baseCondition("jpeg quality " + std::to_string(q));
    c.dev.jpeg_quality = q;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("tone curve gamma 2.2, undeclared");
    c.dev.gamma = 2.2;
    out.push_back(c);
    c.name = "tone curve gamma 2.2, declared";
    c.detector_gamma = 2.2;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("low light, contrast 30, photon noise");
    c.dev.white_grey = 34.0;
    c.dev.black_grey = 4.0;
    c.dev.read_noise_grey = 1.0;
    c.dev.electrons_per_grey = 2.0;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("vignetting 50 % at the corners");
    c.dev.vignetting = 0.5;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("lens distortion k1 -0.22");
    c.distorted = true;
    out.push_back(c);
  }
  {
    auto c = test::baseCondition("camera isp: bayer, denoise, sharpen, gamma, jpeg 85");
    c.dev.bayer = true;
    c.dev.read_noise_grey = 3.0;
    c.dev.gamma = 2.2;
    c.dev.denoise_strength = 10.0;
    c.dev.sharpen_amount = 0.7;
    c.dev.jpeg_quality = 85;
    c.detector_gamma = 2.2;
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST_CASE("imaging chain matrix: the table", "[.chain-table]") {
  // FIDPOSE_CHAIN_POSES (default 60) poses of 3 realisations per cell; FIDPOSE_CHAIN_ONLY runs only the
  // conditions whose name holds it. Each cell's seed comes from its name, so adding a condition leaves
  // the others' trials as they were.
  const char* poses_env = std::getenv("FIDPOSE_CHAIN_POSES");
  const int poses = poses_env != nullptr ? std::max(1, std::atoi(poses_env)) : 60;
  const int realisations = 3;
  const char* only = std::getenv("FIDPOSE_CHAIN_ONLY");
  // z_rms: the corners' error in units of their reported sigma, RMS (1 when the sigma predicts it). The
  // columns after it are OpenCV's pipeline on the same images (chain_opencv.hpp): its detections,
  // estimates, mean NEES, coverage and corner error about the exact projections.
  std::printf("%-52s %-6s %5s %5s %6s %6s %6s %8s %8s %6s | %5s %5s %6s %6s %8s\n", "condition", "target",
              "trial", "est", "NEES", "cov95", "flips", "sig_rep", "err_act", "z_rms", "cvdet", "cvest",
              "cvNEES", "cvcov", "cverr");
  for (const test::ChainCondition& c : conditions()) {
    if (only != nullptr && c.name.find(only) == std::string::npos) continue;
    for (bool board : {false, true}) {
      std::uint64_t seed = 1469598103934665603ULL;  // FNV-1a of the name and the target
      for (const char ch : c.name + (board ? "/board" : "/single"))
        seed = (seed ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
      const test::ChainStats s =
          test::runChainCase(board, c, poses, realisations, seed % 1000000007ULL, /*with_opencv=*/true);
      std::printf("%-52s %-6s %5d %5d %6.2f %6.3f %6d %8.4f %8.4f %6.2f | %5d %5d %6.2f %6.3f %8.4f\n",
                  c.name.c_str(), board ? "board" : "single", s.trials, s.score.estimated, s.score.meanNees(),
                  s.score.coverage95(), s.score.confident_flips, s.reported_sigma_px, s.actual_error_px,
                  s.corner_z_rms, s.opencv_trials_detected, s.opencv.estimated, s.opencv.meanNees(),
                  s.opencv.coverage95(), s.opencv_error_px);
      // The mean NEES by distance (near: < 1 m) and tilt (steep: > 35 degrees).
      double sum[4] = {0, 0, 0, 0};
      int n[4] = {0, 0, 0, 0};
      for (const auto& t : s.per_trial) {
        const int bin = (t[0] < 1.0 ? 0 : 2) + (t[1] > 35.0 ? 1 : 0);
        sum[bin] += t[2];
        ++n[bin];
      }
      std::printf(
          "    near flat %6.2f (%3d)  near steep %6.2f (%3d)  far flat %6.2f (%3d)  far steep %6.2f (%3d)\n",
          n[0] ? sum[0] / n[0] : 0.0, n[0], n[1] ? sum[1] / n[1] : 0.0, n[1], n[2] ? sum[2] / n[2] : 0.0,
          n[2], n[3] ? sum[3] / n[3] : 0.0, n[3]);
      std::fflush(stdout);
    }
  }
}

TEST_CASE("imaging chain: noise-free corners agree with src/sim's", "[estimate][chain]") {
  // Two renderers that share no code, the same pose, PSF and camera, no noise: the detector must find the
  // same corners in both (to the few thousandths of a pixel that 8-bit rounding and the supersampling
  // leave), or one of them forms images wrongly.
  std::mt19937_64 rng(5);
  const test::chain::Camera cam = test::chainCamera(false);
  MarkerMap map;
  test::chain::Target target;
  test::chainTarget(false, &map, &target);
  test::chain::Renderer r(cam, target);
  test::RenderFixture fx;
  RendererLimits limits;
  limits.max_width = cam.width;
  limits.max_height = cam.height;
  limits.max_markers = 4;
  limits.max_supersample = test::chain::kSupersample;
  REQUIRE(fx.init(test::renderCamera(cam.width, cam.height, cam.K(0, 0)), limits).ok());
  fx.sensor.noise_sigma = 0.0;
  fx.scene.background.a = 0.45;
  Detector det;
  DetectorParams params;
  params.dictionaries[0] = DictionaryId::DICT_6X6_250;
  REQUIRE(det.init(DetectorLimits{}, params).ok());
  double diff2 = 0.0;
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Isometry3d T;
    REQUIRE(test::randomChainPose(rng, cam, target, &T));
    test::chain::Optics optics;
    optics.gauss_sigma_px = 0.6;
    REQUIRE(test::formAt(r, T, optics));
    test::chain::Development dev;
    dev.read_noise_grey = 0;
    const cv::Mat grey = r.develop(dev, 1);
    fx.scene.clear();
    test::addMapMarkers(map, T, 1.0, &fx.scene);
    RenderParams rp;
    rp.supersample = test::chain::kSupersample;
    REQUIRE(fx.render(1, rp).ok());

    REQUIRE(det.detect(test::toView(grey)).ok());
    REQUIRE(det.markers().size() == 1);
    const MarkerDetection a = det.markers()[0];
    REQUIRE(det.detect(fx.image.view()).ok());
    REQUIRE(det.markers().size() == 1);
    const MarkerDetection b = det.markers()[0];
    for (int k = 0; k < 4; ++k) {
      // Corners left at the pixel level (a side fit refused) say nothing about the image formation.
      if (a.corner_sigma_px[k] >= kCoarseCornerSigmaPx || b.corner_sigma_px[k] >= kCoarseCornerSigmaPx)
        continue;
      diff2 +=
          0.5 * (std::pow(a.corners[k].x - b.corners[k].x, 2) + std::pow(a.corners[k].y - b.corners[k].y, 2));
      ++compared;
    }
  }
  const double rms = std::sqrt(diff2 / compared);
  CAPTURE(compared, rms);
  CHECK(compared >= 60);
  CHECK(rms <= 0.005);
}

TEST_CASE("imaging chain: the demosaic and white balance give back a grey scene", "[estimate][chain]") {
  // A mosaic decoded under the wrong pattern name, or white balance with the wrong channels, leaves a
  // chequer of the channels' sensitivities on a uniform surface.
  const test::chain::Camera cam = test::chainCamera(false);
  MarkerMap map;
  test::chain::Target target;
  test::chainTarget(false, &map, &target);
  test::chain::Renderer r(cam, target);
  std::mt19937_64 rng(9);
  Eigen::Isometry3d T;
  REQUIRE(test::randomChainPose(rng, cam, target, &T));
  REQUIRE(test::formAt(r, T, test::chain::Optics{}));
  test::chain::Development dev;
  dev.read_noise_grey = 0;
  const cv::Mat plain = r.develop(dev, 1);
  dev.bayer = true;
  const cv::Mat mosaic = r.develop(dev, 1);
  // Away from the target's edges (3 px), the two agree within a grey level.
  cv::Mat edges;
  cv::Canny(plain, edges, 20, 40);
  cv::dilate(edges, edges, cv::Mat(), cv::Point(-1, -1), 3);
  int far = 0, off = 0;
  for (int y = 2; y < plain.rows - 2; ++y) {
    for (int x = 2; x < plain.cols - 2; ++x) {
      if (edges.at<std::uint8_t>(y, x) != 0) continue;
      ++far;
      off += std::abs(plain.at<std::uint8_t>(y, x) - mosaic.at<std::uint8_t>(y, x)) > 1 ? 1 : 0;
    }
  }
  CAPTURE(far, off);
  CHECK(far > 100000);
  CHECK(off == 0);
}

TEST_CASE("imaging chain: OpenCV's corners share the pixel-centre convention", "[estimate][chain]") {
  // OpenCV, fidpose and the chain all put pixel centres at integer coordinates. On noise-free renders, the
  // mean of OpenCV's corner errors (chain_opencv.hpp) about the exact projections must be near zero: a
  // half-pixel offset between the conventions would show as 0.5 px along each axis. The scatter is not
  // asserted: with the default 11 x 11 cornerSubPix window, OpenCV's corners on these 26-80 px markers
  // move along the diagonals (0.8-1.3 px RMS here, mostly outwards), which is OpenCV's accuracy, not a
  // convention, and it cancels in the mean over the four corners of a marker.
  for (bool board : {false, true}) {
    std::mt19937_64 rng(board ? 11 : 7);
    const test::chain::Camera cam = test::chainCamera(false);
    MarkerMap map;
    test::chain::Target target;
    test::chainTarget(board, &map, &target);
    test::chain::Renderer r(cam, target);
    const test::OpenCvPipeline opencv(board, map, cam);
    double sum_x = 0, sum_y = 0, sq = 0;
    int n = 0;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Isometry3d T;
      REQUIRE(test::randomChainPose(rng, cam, target, &T));
      test::chain::Optics optics;
      optics.gauss_sigma_px = 0.6;
      REQUIRE(test::formAt(r, T, optics));
      test::chain::Development dev;
      dev.read_noise_grey = 0;
      const test::OpenCvResult o = opencv.run(r.develop(dev, 1));
      for (const test::OpenCvMarker& m : o.markers) {
        for (std::size_t k = 0; k < 4; ++k) {
          const cv::Point2d exact =
              r.project(test::toCv(map.cornersT(static_cast<std::size_t>(m.map_index))[k]));
          const double ex = m.corners[k].x - exact.x, ey = m.corners[k].y - exact.y;
          sum_x += ex;
          sum_y += ey;
          sq += 0.5 * (ex * ex + ey * ey);
          ++n;
        }
      }
    }
    const double mean_x = sum_x / n, mean_y = sum_y / n, rms = std::sqrt(sq / n);
    CAPTURE(board, n, mean_x, mean_y, rms);
    CHECK(n >= (board ? 300 : 60));
    CHECK(std::fabs(mean_x) <= 0.05);
    CHECK(std::fabs(mean_y) <= 0.05);
  }
}

TEST_CASE("imaging chain: the OpenCV baseline's covariance is honest on white-noise corners",
          "[estimate][chain]") {
  // The board's exact corner projections plus white noise of 0.2 px, through the baseline's solvePnP and
  // covariance (chain_opencv.hpp): scored as the table scores it, NEES / 6 follows F(6, 2n - 6) (the
  // residual sigma is an estimate), mean 6 x 42 / 40 = 6.3 and 95 % coverage 92.6 % for all 24 corners.
  // A wrong order, sign or frame in the conversion to poseError's convention would break both.
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 0.2);
  MarkerMap map;
  test::chain::Target target;
  test::chainTarget(true, &map, &target);
  test::PoseScore score;
  for (int trial = 0; trial < 400; ++trial) {
    const test::chain::Camera cam = test::chainCamera(trial % 2 == 1);
    Eigen::Isometry3d T;
    REQUIRE(test::randomChainPose(rng, cam, target, &T));
    std::vector<cv::Point3d> object;
    for (std::size_t i = 0; i < map.size(); ++i) {
      for (const Eigen::Vector3d& c : map.cornersT(i)) object.push_back(test::toCv(c));
    }
    const Eigen::Matrix3d R = T.linear();
    const cv::Matx33d Rcv(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
    cv::Vec3d rvec;
    cv::Rodrigues(Rcv, rvec);
    const cv::Vec3d tvec(T.translation().x(), T.translation().y(), T.translation().z());
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, rvec, tvec, cv::Mat(cam.K), cv::Mat(cam.dist), image);
    for (cv::Point2d& p : image) p += cv::Point2d(noise(rng), noise(rng));
    Pose estimate;
    PoseCovariance cov;
    double sigma = 0;
    REQUIRE(test::opencvPnP(object, image, cam.K, cam.dist, cv::SOLVEPNP_ITERATIVE, &estimate, &cov, &sigma));
    (void)score.add(T, estimate, cov);
  }
  CAPTURE(score.meanNees(), score.coverage95());
  CHECK(score.meanNees() > 5.3);
  CHECK(score.meanNees() < 7.4);
  CHECK(score.coverage95() > 0.89);
  CHECK(score.coverage95() < 0.96);
}
