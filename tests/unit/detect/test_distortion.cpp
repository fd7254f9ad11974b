// SPDX-License-Identifier: Apache-2.0
// Corner refinement under lens distortion: with the camera given, each side is fitted as a straight line of
// the undistorted plane and the corners are unbiased, their reported sigma honest, and a board's pose
// covariance tells the truth; without it the straight image lines are biased by the sides' curvature.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Geometry>

#include "camera/camera_model.hpp"
#include "camera/pinhole_radtan.hpp"
#include "detect/detector.hpp"
#include "detect/side_frame.hpp"
#include "detect/undistortion_map.hpp"
#include "estimate/target_pose.hpp"
#include "geometry/pose.hpp"
#include "geometry/pose_error.hpp"
#include "image/image_buffer.hpp"
#include "map/grid_board.hpp"
#include "support/render_fixture.hpp"
#include "synthetic_scoring.hpp"

using namespace fidpose;

namespace {

constexpr int kWidth = 1024;
constexpr int kHeight = 768;
constexpr double kFocal = 1000.0;

PinholeRadtan renderCamera(double k1, double k2) {
  return test::renderCamera(kWidth, kHeight, kFocal, k1, k2);
}

// A pose facing the camera (marker +z towards it), turned by `spin` about its normal and tilted by `tilt`
// about an in-plane axis, its centre on the ray of pixel `px` at depth z.
Pose facingPose(const PinholeRadtan& cam, Point2 px, double z, double spin, double tilt) {
  Eigen::Vector3d ray;
  REQUIRE(cam.unproject(px, &ray));
  const Eigen::Vector3d axis(std::cos(0.5), std::sin(0.5), 0.0);
  return makePose(test::facingRotation(spin, tilt, axis), ray * (z / ray.z()));
}

// One fixture for every case, set up once (4x supersampling at this size takes a third of a gigabyte),
// its scene emptied and its camera and the standard sensor set on each call.
test::RenderFixture& fixture(const PinholeRadtan& cam) {
  static test::RenderFixture fx;
  static bool ready = false;
  if (!ready) {
    RendererLimits limits;
    limits.max_width = kWidth;
    limits.max_height = kHeight;
    limits.max_markers = 32;
    limits.max_supersample = 4;
    REQUIRE(fx.init(cam, limits).ok());
    ready = true;
  }
  fx.camera = cam;
  fx.scene = Scene{};
  fx.sensor = test::standardSensor();
  return fx;
}

DetectorLimits limits() {
  DetectorLimits l;
  l.max_width = kWidth;
  l.max_height = kHeight;
  return l;
}

// Corner errors against the rendered truth over many noise realisations.
struct CornerStats {
  double bias_px = 0;   ///< RMS over corners of the length of the corner's mean error
  double rms_px = 0;    ///< RMS error per corner (Euclidean)
  double ratio = 0;     ///< RMS per-axis error / RMS reported per-axis sigma
  double sigma_px = 0;  ///< RMS reported per-axis sigma
  int corners = 0;      ///< corner detections counted
};

CornerStats cornerStats(const std::vector<std::vector<Eigen::Vector2d>>& errors,
                        const std::vector<double>& sigma2) {
  CornerStats s;
  double e2 = 0, b2 = 0, s2 = 0;
  int corner_sets = 0;
  for (const auto& per_corner : errors) {
    if (per_corner.empty()) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& e : per_corner) {
      mean += e;
      e2 += e.squaredNorm();
      ++s.corners;
    }
    mean /= static_cast<double>(per_corner.size());
    b2 += mean.squaredNorm();
    ++corner_sets;
  }
  for (double v : sigma2) s2 += v;
  s.bias_px = std::sqrt(b2 / corner_sets);
  s.rms_px = std::sqrt(e2 / s.corners);
  s.sigma_px = std::sqrt(s2 / static_cast<double>(sigma2.size()));
  s.ratio = std::sqrt(e2 / (2.0 * s2));
  return s;
}

}  // namespace

TEST_CASE("the undistortion table holds each pixel's unprojection", "[detect]") {
  const double radtan[5] = {-0.25, 0.05, 0.001, -0.0015, 0.0};
  const double fisheye[4] = {0.05, -0.01, 0.003, -0.001};
  const CameraModel cams[2] = {CameraModel::radTan(320, 240, 300, 305, 161.2, 118.7, radtan),
                               CameraModel::fisheye(320, 240, 120, 121, 159.3, 120.4, fisheye)};
  for (const CameraModel& cam : cams) {
    UndistortionMap map;
    REQUIRE(map.init(cam).ok());
    double worst_table = 0, worst_round_trip = 0;
    for (int y = 0; y < cam.height(); y += 7) {
      for (int x = 0; x < cam.width(); x += 5) {
        Point2 xn;
        REQUIRE(map.at(x, y, &xn));
        Eigen::Vector3d ray;
        REQUIRE(cam.unproject(Eigen::Vector2d(x, y), &ray));
        worst_table =
            std::max({worst_table, std::fabs(xn.x - ray.x() / ray.z()), std::fabs(xn.y - ray.y() / ray.z())});
        // Sub-pixel points through undistort and distort come back.
        const Point2 p = {x + 0.37, y + 0.61};
        Point2 xs, back;
        double J[2][2];
        REQUIRE(map.undistort(p, &xs));
        REQUIRE(map.distort(xs, &back, J));
        worst_round_trip = std::max({worst_round_trip, std::fabs(back.x - p.x), std::fabs(back.y - p.y)});
      }
    }
    CHECK(worst_table < 2e-6);  // float storage of coordinates up to ~1.5
    CHECK(worst_round_trip < 1e-8);
    Point2 xn;
    CHECK_FALSE(map.at(-1, 0, &xn));
    CHECK_FALSE(map.at(0, cam.height(), &xn));
  }
}

TEST_CASE("corners intersected in side frames have the Jacobian of numeric differences", "[detect]") {
  const double fisheye[4] = {0.05, -0.01, 0.003, -0.001};
  const double radtan[5] = {-0.25, 0.05, 0.001, -0.0015, 0.0};
  const CameraModel cams[2] = {CameraModel::fisheye(640, 480, 250, 252, 319.3, 240.4, fisheye),
                               CameraModel::radTan(640, 480, 600, 605, 321.2, 238.7, radtan)};
  for (const CameraModel& cam : cams) {
    UndistortionMap map;
    REQUIRE(map.init(cam).ok());
    // Two sides of a marker near the image corner, fitted in their own frames.
    SideFrame f0, f1;
    REQUIRE(makeSideFrame(map, {80.0, 150.0}, &f0));
    REQUIRE(makeSideFrame(map, {140.0, 75.0}, &f1));
    EdgeLine l0, l1;
    l0.n = {std::cos(3.0), std::sin(3.0)};
    l0.m = {80.5, 149.0};
    l1.n = {std::cos(-1.4), std::sin(-1.4)};
    l1.m = {139.0, 75.5};
    l0.cov[0][0] = 1e-5, l0.cov[0][1] = l0.cov[1][0] = 2e-6, l0.cov[1][1] = 4e-4;
    l1.cov[0][0] = 2e-5, l1.cov[0][1] = l1.cov[1][0] = -1e-6, l1.cov[1][1] = 3e-4;
    Point2 p;
    double cov[3], jac[2][2][2];
    REQUIRE(intersectInFrames(map, l0, f0, l1, f1, &p, cov, jac));
    // The corner lies on both lines in their frames.
    Point2 x;
    REQUIRE(map.undistort(p, &x));
    CHECK(std::fabs(dot(l0.n, f0.fromNormalized(x) - l0.m)) < 1e-6);
    CHECK(std::fabs(dot(l1.n, f1.fromNormalized(x) - l1.m)) < 1e-6);
    // Perturbations as the fit's: the normal rotated about m by dtheta, then the line moved along it.
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      for (int a = 0; a < 2; ++a) {
        Point2 plus, minus;
        for (int sign : {1, -1}) {
          EdgeLine e[2] = {l0, l1};
          const double dt = a == 0 ? sign * h : 0.0;
          const double dr = a == 1 ? sign * h : 0.0;
          const Point2 n = e[k].n;
          e[k].n = {std::cos(dt) * n.x - std::sin(dt) * n.y, std::sin(dt) * n.x + std::cos(dt) * n.y};
          e[k].m = e[k].m + dr * e[k].n;
          double c2[3], j2[2][2][2];
          REQUIRE(intersectInFrames(map, e[0], f0, e[1], f1, sign > 0 ? &plus : &minus, c2, j2));
        }
        for (int row = 0; row < 2; ++row) {
          const double numeric = ((row == 0 ? plus.x - minus.x : plus.y - minus.y)) / (2 * h);
          CHECK(jac[k][row][a] == Approx(numeric).epsilon(1e-5).margin(1e-6));
        }
      }
    }
  }
}

TEST_CASE("with the camera, corners near the image corners of a distorted lens are unbiased and honest",
          "[detect]") {
  struct Lens {
    double k1, k2;
  };
  const Lens lens = GENERATE(Lens{-0.08, 0.01}, Lens{-0.25, 0.05});
  const PinholeRadtan cam = renderCamera(lens.k1, lens.k2);
  const CameraModel model = cam.toCameraModel();

  // Markers of ~110 px near the four image corners, at mid-edges and in the centre; slight tilts.
  const Point2 centres[9] = {{120, 115}, {904, 115}, {904, 653}, {120, 653}, {512, 100},
                             {512, 668}, {110, 384}, {914, 384}, {512, 384}};
  test::RenderFixture& fx = fixture(cam);
  Scene& scene = fx.scene;
  scene.background.a = 0.45;
  for (int i = 0; i < 9; ++i) {
    MarkerItem m;
    m.id = 3 + i;
    m.side_m = 0.11;
    m.T_C_M = facingPose(cam, centres[i], 1.0, 0.3 * i, 0.25);
    scene.markers.push_back(m);
  }
  RenderParams render;
  render.supersample = 4;
  REQUIRE(fx.renderClean(render).ok());
  for (const MarkerTruth& t : fx.truth()) REQUIRE(t.visible);

  Detector plain, undistorting;
  REQUIRE(plain.init(limits(), DetectorParams{}).ok());
  REQUIRE(undistorting.init(limits(), DetectorParams{}).ok());
  REQUIRE(undistorting.setCamera(model).ok());

  constexpr int kTrials = 120;
  std::vector<std::vector<Eigen::Vector2d>> errors[2];
  std::vector<double> sigma2[2];
  for (auto& e : errors) e.assign(9 * 4, {});
  const ImageBuffer& image = fx.image;
  int found[2] = {0, 0};
  for (int trial = 0; trial < kTrials; ++trial) {
    REQUIRE(fx.applySensor(5000 + static_cast<std::uint64_t>(trial)).ok());
    Detector* dets[2] = {&plain, &undistorting};
    for (int w = 0; w < 2; ++w) {
      REQUIRE(dets[w]->detect(image.view()).ok());
      for (const MarkerDetection& d : dets[w]->markers()) {
        const int i = d.id - 3;
        if (i < 0 || i >= 9) continue;
        ++found[w];
        for (int k = 0; k < 4; ++k) {
          const Point2 t = fx.truth()[static_cast<std::size_t>(i)].corners[k];
          errors[w][static_cast<std::size_t>(4 * i + k)].emplace_back(d.corners[k].x - t.x,
                                                                      d.corners[k].y - t.y);
          sigma2[w].push_back(d.corner_sigma_px[k] * d.corner_sigma_px[k]);
        }
      }
    }
  }
  CHECK(found[0] >= 9 * kTrials - 2);
  CHECK(found[1] >= 9 * kTrials - 2);
  const CornerStats without = cornerStats(errors[0], sigma2[0]);
  const CornerStats with = cornerStats(errors[1], sigma2[1]);
  std::printf(
      "k1 %.2f k2 %.2f  without camera: bias %.4f px rms %.4f px sigma %.4f px ratio %.2f | "
      "with camera: bias %.4f px rms %.4f px sigma %.4f px ratio %.2f\n",
      lens.k1, lens.k2, without.bias_px, without.rms_px, without.sigma_px, without.ratio, with.bias_px,
      with.rms_px, with.sigma_px, with.ratio);
  CHECK(with.ratio > 0.8);
  CHECK(with.ratio < 1.25);
  CHECK(with.bias_px < 0.3 * without.bias_px);
  CHECK(with.rms_px < 0.6 * without.rms_px);
  CHECK(with.bias_px < 0.5 * with.sigma_px);
}

TEST_CASE("with the camera, a board's pose under barrel distortion has an honest covariance", "[detect]") {
  const PinholeRadtan cam = renderCamera(-0.08, 0.01);
  const CameraModel model = cam.toCameraModel();
  constexpr double kSide = 0.08, kGap = 0.016;
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  REQUIRE(makeGridBoard(3, 4, kSide, kGap, DictionaryId::DICT_6X6_250, 0, &map).ok());
  const Pose truth = facingPose(cam, {522, 380}, 0.5, 0.1, 20.0 * M_PI / 180.0);

  test::RenderFixture& fx = fixture(cam);
  fx.scene.background.a = 0.45;
  test::addBoardPlate(truth, kSide, kGap, &fx.scene);
  test::addMapMarkers(map, truth, 0.0, &fx.scene);
  RenderParams render;
  render.supersample = 4;
  REQUIRE(fx.renderClean(render).ok());
  for (const MarkerTruth& t : fx.truth()) REQUIRE(t.visible);

  Detector plain, undistorting;
  REQUIRE(plain.init(limits(), DetectorParams{}).ok());
  REQUIRE(undistorting.init(limits(), DetectorParams{}).ok());
  REQUIRE(undistorting.setCamera(model).ok());
  TargetPoseEstimator estimator;
  REQUIRE(estimator.init(16).ok());

  // Enough trials for the coverage's sampling error (~0.007) to sit well inside the 93-97 % band.
  constexpr int kTrials = 1000;
  constexpr double kChi2Dof6Q95 = 12.592;
  double nees[2] = {0, 0};
  int inside[2] = {0, 0}, estimated[2] = {0, 0};
  const ImageBuffer& image = fx.image;
  for (int trial = 0; trial < kTrials; ++trial) {
    REQUIRE(fx.applySensor(9000 + static_cast<std::uint64_t>(trial)).ok());
    Detector* dets[2] = {&plain, &undistorting};
    for (int w = 0; w < 2; ++w) {
      REQUIRE(dets[w]->detect(image.view()).ok());
      const FixedVector<MarkerDetection>& d = dets[w]->markers();
      TargetPose tp;
      if (!estimator.estimate(model, map, d.data(), static_cast<int>(d.size()), &tp).ok()) continue;
      const Eigen::Matrix<double, 6, 1> e = poseError(truth, tp.refined.T_C_T);
      const double q = e.dot(tp.refined.cov.ldlt().solve(e));
      nees[w] += q;
      inside[w] += q < kChi2Dof6Q95 ? 1 : 0;
      ++estimated[w];
    }
  }
  REQUIRE(estimated[1] == kTrials);
  const double mean_nees[2] = {nees[0] / std::max(estimated[0], 1), nees[1] / estimated[1]};
  const double coverage[2] = {static_cast<double>(inside[0]) / std::max(estimated[0], 1),
                              static_cast<double>(inside[1]) / estimated[1]};
  std::printf(
      "board, k1 -0.08 k2 0.01, %d trials: without camera NEES %.2f coverage95 %.3f | with camera "
      "NEES %.2f coverage95 %.3f\n",
      kTrials, mean_nees[0], coverage[0], mean_nees[1], coverage[1]);
  CHECK(mean_nees[1] > 0.9 * 6.0);
  CHECK(mean_nees[1] < 1.1 * 6.0);
  CHECK(coverage[1] >= 0.93);
  CHECK(coverage[1] <= 0.97);
  CHECK(mean_nees[0] > 2.0 * mean_nees[1]);  // the straight image lines are what the camera fixes
}

TEST_CASE("setCamera checks the camera, and detect() the image size against it", "[detect]") {
  Detector det;
  const double d[5] = {-0.1, 0.01, 0, 0, 0};
  const CameraModel cam = CameraModel::radTan(320, 240, 300, 300, 159.5, 119.5, d);
  CHECK_FALSE(det.setCamera(cam).ok());  // before init
  DetectorLimits l;
  l.max_width = 320;
  l.max_height = 240;
  REQUIRE(det.init(l, DetectorParams{}).ok());
  CHECK(det.setCamera(CameraModel::radTan(640, 480, 300, 300, 319.5, 239.5, d)).code ==
        StatusCode::kCapacityExceeded);
  CHECK_FALSE(det.setCamera(CameraModel::radTan(320, 240, -1, 300, 159.5, 119.5, d)).ok());
  REQUIRE(det.setCamera(cam).ok());
  ImageBuffer small(200, 100), right(320, 240);
  CHECK(det.detect(small.view()).code == StatusCode::kInvalidArgument);
  CHECK(det.detect(right.view()).ok());
  det.clearCamera();
  CHECK(det.detect(small.view()).ok());
}
