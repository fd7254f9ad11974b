// SPDX-License-Identifier: Apache-2.0
// Single-marker pose: the planar pair of solutions, refinement with the corners' joint covariance, and the
// statistics of the reported covariance on corners with known noise.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "estimate/marker_pose.hpp"
#include "geometry/pose_error.hpp"
#include "geometry/so3.hpp"
#include "support/render_fixture.hpp"

using namespace fidpose;

namespace {

const CameraModel& kCamera = test::boardCamera();

// A marker at `distance` metres, tilted by `tilt_rad` about its y axis, facing the camera.
Pose markerPose(double distance, double tilt_rad, double spin_rad) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(spin_rad, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  return makePose(R, Eigen::Vector3d(0.03, -0.02, distance));
}

// The marker's corners seen through kCamera, with independent Gaussian noise of `sigma_px` per axis.
MarkerDetection noisyCorners(const Pose& T_C_M, double side, double sigma_px, std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  Eigen::Vector3d corners[4];
  markerCorners(side, corners);
  MarkerDetection d;
  for (int c = 0; c < 4; ++c) {
    Eigen::Vector2d px;
    REQUIRE(kCamera.project(T_C_M * corners[c], &px));
    d.corners[c] = {px.x() + (sigma_px > 0 ? noise(*rng) : 0.0), px.y() + (sigma_px > 0 ? noise(*rng) : 0.0)};
  }
  for (int a = 0; a < 8; ++a) {
    for (int b = 0; b < 8; ++b) d.corners_cov_px2[a][b] = a == b ? sigma_px * sigma_px : 0.0;
  }
  return d;
}

}  // namespace

TEST_CASE("noiseless corners give the true pose among the planar pair", "[estimate]") {
  for (double tilt : {0.0, 0.3, 0.8, 1.2}) {
    const Pose truth = markerPose(0.6, tilt, 0.4);
    std::mt19937_64 rng(1);
    MarkerDetection d = noisyCorners(truth, 0.1, 0.0, &rng);
    for (int a = 0; a < 8; ++a) d.corners_cov_px2[a][a] = 1e-4;
    MarkerPose mp;
    REQUIRE(estimateMarkerPose(kCamera, d, 0.1, &mp).ok());
    CAPTURE(tilt);
    const Eigen::Matrix<double, 6, 1> e = poseError(truth, mp.best.T_C_T);
    CHECK(e.head<3>().norm() < 1e-9);
    CHECK(e.tail<3>().norm() < 1e-9);
    CHECK(mp.best.T_C_T.linear().determinant() == Approx(1.0).margin(1e-12));
    CHECK(mp.best.chi2 < 1e-12);
  }
}

TEST_CASE("the pose covariance matches the scatter for known corner noise (NEES, 95 % coverage)",
          "[estimate]") {
  struct Case {
    double distance, tilt;
  };
  for (const Case c : {Case{0.3, 0.0}, Case{0.3, M_PI / 4}, Case{1.0, M_PI / 4}}) {
    const Pose truth = markerPose(c.distance, c.tilt, 0.2);
    std::mt19937_64 rng(42);
    constexpr int kTrials = 2000;
    double nees = 0.0;
    int inside = 0, confident_wrong = 0;
    for (int i = 0; i < kTrials; ++i) {
      const MarkerDetection d = noisyCorners(truth, 0.1, 0.1, &rng);
      MarkerPose mp;
      REQUIRE(estimateMarkerPose(kCamera, d, 0.1, &mp).ok());
      const Eigen::Matrix<double, 6, 1> e = poseError(truth, mp.best.T_C_T);
      const double q = e.dot(mp.best.cov.ldlt().solve(e));
      nees += q;
      inside += q < 12.592;                            // chi-square(6) 95 %
      confident_wrong += !mp.ambiguous && q > 22.458;  // outside the 99.9 % ellipsoid
    }
    CAPTURE(c.distance, c.tilt, nees / kTrials, inside);
    CHECK(nees / kTrials == Approx(6.0).epsilon(0.10));
    CHECK(inside >= 0.93 * kTrials);
    CHECK(inside <= 0.97 * kTrials);
    CHECK(confident_wrong <= kTrials / 500);
  }
}

TEST_CASE("a small nearly frontal marker is flagged ambiguous or right, never confidently wrong",
          "[estimate]") {
  // 30 mm at 2 m: about 15 px, where the planar pair is hard to tell apart.
  const Pose truth = markerPose(2.0, 0.05, 0.3);
  std::mt19937_64 rng(7);
  int ambiguous = 0, confident_wrong = 0;
  constexpr int kTrials = 2000;
  for (int i = 0; i < kTrials; ++i) {
    const MarkerDetection d = noisyCorners(truth, 0.03, 0.1, &rng);
    MarkerPose mp;
    REQUIRE(estimateMarkerPose(kCamera, d, 0.03, &mp).ok());
    ambiguous += mp.ambiguous;
    const Eigen::Matrix<double, 6, 1> e = poseError(truth, mp.best.T_C_T);
    confident_wrong += !mp.ambiguous && e.dot(mp.best.cov.ldlt().solve(e)) > 22.458;
  }
  CAPTURE(ambiguous);
  CHECK(ambiguous > kTrials / 2);  // the test case is one where the ambiguity is real
  CHECK(confident_wrong <= kTrials / 1000 + 1);
}

TEST_CASE("refinement converges from a perturbed start and refuses bad input", "[estimate]") {
  const Pose truth = markerPose(0.8, 0.5, 1.0);
  std::mt19937_64 rng(3);
  MarkerDetection d = noisyCorners(truth, 0.1, 0.0, &rng);
  ObservationBlock block;
  block.count = 4;
  markerCorners(0.1, block.p_T);
  for (int c = 0; c < 4; ++c) block.px[c] = {d.corners[c].x, d.corners[c].y};
  block.cov_px2 = Eigen::Matrix<double, 8, 8>::Identity() * 0.01;
  Pose start = truth;
  start.linear() = expSO3(Eigen::Vector3d(0.05, -0.04, 0.03)) * truth.linear();
  start.translation() += Eigen::Vector3d(0.01, -0.02, 0.05);
  RefineResult r;
  REQUIRE(refinePose(kCamera, &block, 1, start, RefineOptions{}, &r).ok());
  CHECK(poseError(truth, r.T_C_T).norm() < 1e-8);
  CHECK(r.rms_px < 1e-6);
  SECTION("no points") {
    CHECK(refinePose(kCamera, &block, 0, start, {}, &r).code == StatusCode::kInvalidArgument);
  }
  SECTION("a covariance that is not positive") {
    block.cov_px2(0, 0) = -1.0;
    CHECK_FALSE(refinePose(kCamera, &block, 1, start, {}, &r).ok());
  }
  SECTION("a bad side length") {
    MarkerPose mp;
    CHECK(estimateMarkerPose(kCamera, d, -1.0, &mp).code == StatusCode::kInvalidArgument);
    CHECK(estimateMarkerPose(kCamera, d, NAN, &mp).code == StatusCode::kInvalidArgument);
  }
}
