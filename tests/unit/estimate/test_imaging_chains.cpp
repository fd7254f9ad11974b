// SPDX-License-Identifier: Apache-2.0
// The reported uncertainty on images formed independently of src/sim (chain_trials.hpp): a matrix of
// imaging conditions, each over single markers and boards at a fresh random pose per trial.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <opencv2/imgproc.hpp>

#include <catch2/catch.hpp>

#include "detect/corner_refine.hpp"
#include "support/render_fixture.hpp"
#include "tools/common/chain/chain_opencv.hpp"
#include "tools/common/chain/chain_trials.hpp"

using namespace fidpose;

namespace {

// A noise-free frame of the chain at a fresh random pose (returned in *T), 0.6 px Gaussian PSF.
cv::Mat noiseFreeFrame(std::mt19937_64& rng, const tools::chain::Camera& cam,
                       const tools::chain::Target& target, tools::chain::Renderer& r, Eigen::Isometry3d* T) {
  REQUIRE(tools::randomChainPose(rng, cam, target, T));
  tools::chain::Optics optics;
  optics.gauss_sigma_px = 0.6;
  REQUIRE(tools::formAt(r, *T, optics));
  tools::chain::Development dev;
  dev.read_noise_grey = 0;
  return r.develop(dev, 1);
}

}  // namespace

TEST_CASE("imaging chain: noise-free corners agree with src/sim's", "[estimate][chain]") {
  // Two renderers that share no code, the same pose, PSF and camera, no noise: the detector must find the
  // same corners in both (to the few thousandths of a pixel that 8-bit rounding and the supersampling
  // leave), or one of them forms images wrongly.
  std::mt19937_64 rng(5);
  const tools::chain::Camera cam = tools::chainCamera(false);
  MarkerMap map;
  tools::chain::Target target;
  tools::chainTarget(false, &map, &target);
  tools::chain::Renderer r(cam, target);
  test::RenderFixture fx;
  RendererLimits limits;
  limits.max_width = cam.width;
  limits.max_height = cam.height;
  limits.max_markers = 4;
  limits.max_supersample = tools::chain::kSupersample;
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
    const cv::Mat grey = noiseFreeFrame(rng, cam, target, r, &T);
    fx.scene.clear();
    test::addMapMarkers(map, T, 1.0, &fx.scene);
    RenderParams rp;
    rp.supersample = tools::chain::kSupersample;
    REQUIRE(fx.render(1, rp).ok());

    REQUIRE(det.detect(tools::toView(grey)).ok());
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
  const tools::chain::Camera cam = tools::chainCamera(false);
  MarkerMap map;
  tools::chain::Target target;
  tools::chainTarget(false, &map, &target);
  tools::chain::Renderer r(cam, target);
  std::mt19937_64 rng(9);
  Eigen::Isometry3d T;
  REQUIRE(tools::randomChainPose(rng, cam, target, &T));
  REQUIRE(tools::formAt(r, T, tools::chain::Optics{}));
  tools::chain::Development dev;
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
    const tools::chain::Camera cam = tools::chainCamera(false);
    MarkerMap map;
    tools::chain::Target target;
    tools::chainTarget(board, &map, &target);
    tools::chain::Renderer r(cam, target);
    const tools::OpenCvPipeline opencv(board, map, cam);
    double sum_x = 0, sum_y = 0, sq = 0;
    int n = 0;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Isometry3d T;
      const tools::OpenCvResult o = opencv.run(noiseFreeFrame(rng, cam, target, r, &T));
      for (const tools::OpenCvMarker& m : o.markers) {
        for (std::size_t k = 0; k < 4; ++k) {
          const cv::Point2d exact =
              r.project(tools::toCv(map.cornersT(static_cast<std::size_t>(m.map_index))[k]));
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
  tools::chain::Target target;
  tools::chainTarget(true, &map, &target);
  tools::PoseScore score;
  for (int trial = 0; trial < 400; ++trial) {
    const tools::chain::Camera cam = tools::chainCamera(trial % 2 == 1);
    Eigen::Isometry3d T;
    REQUIRE(tools::randomChainPose(rng, cam, target, &T));
    std::vector<cv::Point3d> object;
    for (std::size_t i = 0; i < map.size(); ++i) {
      for (const Eigen::Vector3d& c : map.cornersT(i)) object.push_back(tools::toCv(c));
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
    REQUIRE(
        tools::opencvPnP(object, image, cam.K, cam.dist, cv::SOLVEPNP_ITERATIVE, &estimate, &cov, &sigma));
    (void)score.add(T, estimate, cov);
  }
  CAPTURE(score.meanNees(), score.coverage95());
  CHECK(score.meanNees() > 5.3);
  CHECK(score.meanNees() < 7.4);
  CHECK(score.coverage95() > 0.89);
  CHECK(score.coverage95() < 0.96);
}
