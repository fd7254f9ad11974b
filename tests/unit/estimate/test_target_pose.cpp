// SPDX-License-Identifier: Apache-2.0
// Target pose from many markers against a map: RANSAC with wrong markers, rotation-symmetric dot markers,
// and the statistics of the refined pose's covariance for corners of known noise.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "estimate/pose_refine.hpp"
#include "estimate/target_pose.hpp"
#include "geometry/pose_error.hpp"
#include "geometry/so3.hpp"
#include "map/grid_board.hpp"
#include "support/render_fixture.hpp"

using namespace fidpose;

namespace {

const CameraModel& kCamera = test::boardCamera();

// Detections of every map marker seen from T_C_T, corners with Gaussian noise sigma_px per axis.
std::vector<MarkerDetection> observe(const MarkerMap& map, const Pose& T_C_T, double sigma_px,
                                     std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  std::vector<MarkerDetection> out;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const MapMarker& m = map.marker(i);
    MarkerDetection d;
    d.kind = m.kind;
    d.dictionary = m.dictionary;
    d.id = m.id;
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector2d px;
      REQUIRE(kCamera.project(T_C_T * map.cornersT(i)[static_cast<std::size_t>(c)], &px));
      d.corners[c] = {px.x() + noise(*rng), px.y() + noise(*rng)};
      d.corner_sigma_px[c] = sigma_px;
    }
    for (int a = 0; a < 8; ++a) d.corners_cov_px2[a][a] = sigma_px * sigma_px;
    out.push_back(d);
  }
  return out;
}

}  // namespace

TEST_CASE("a 12-marker board: NEES and 95 % coverage of the target pose for known corner noise",
          "[estimate]") {
  MarkerMap map;
  REQUIRE(map.init(64).ok());
  REQUIRE(makeGridBoard(3, 4, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, &map).ok());
  TargetPoseEstimator est;
  REQUIRE(est.init(64).ok());
  for (double distance : {0.5, 2.0}) {
    const Pose truth = test::boardFacingPose(distance, 0.4);
    std::mt19937_64 rng(11);
    constexpr int kTrials = 2000;
    double nees = 0.0;
    int inside = 0, dropped = 0;
    for (int t = 0; t < kTrials; ++t) {
      const std::vector<MarkerDetection> dets = observe(map, truth, 0.1, &rng);
      TargetPose pose;
      REQUIRE(est.estimate(kCamera, map, dets.data(), static_cast<int>(dets.size()), &pose).ok());
      // A good marker is left out only when its corners' chi-square passes the 99.9 % quantile.
      dropped += 12 - pose.markers_used;
      const Eigen::Matrix<double, 6, 1> e = poseError(truth, pose.refined.T_C_T);
      const double q = e.dot(pose.refined.cov.ldlt().solve(e));
      nees += q;
      inside += q < 12.592;
    }
    CAPTURE(distance, nees / kTrials, inside, dropped);
    CHECK(dropped <= 12 * kTrials / 300);
    CHECK(nees / kTrials == Approx(6.0).epsilon(0.10));
    CHECK(inside >= 0.93 * kTrials);
    CHECK(inside <= 0.97 * kTrials);
  }
}

TEST_CASE("markers with a wrong id and outlier corners do not move the pose", "[estimate]") {
  MarkerMap map;
  REQUIRE(map.init(64).ok());
  REQUIRE(makeGridBoard(3, 4, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, &map).ok());
  TargetPoseEstimator est;
  REQUIRE(est.init(64).ok());
  const Pose truth = test::boardFacingPose(0.8, 0.3);
  std::mt19937_64 rng(5);
  std::vector<MarkerDetection> dets = observe(map, truth, 0.1, &rng);
  // Two markers read with each other's id (a wrong id: their corners belong elsewhere on the board), and
  // a detection of an id the map does not have.
  std::swap(dets[1].id, dets[6].id);
  MarkerDetection stranger = dets[0];
  stranger.id = 200;
  dets.push_back(stranger);
  TargetPose pose;
  REQUIRE(est.estimate(kCamera, map, dets.data(), static_cast<int>(dets.size()), &pose).ok());
  CHECK(pose.markers_matched == 12);
  CHECK(pose.markers_used == 10);
  const Eigen::Matrix<double, 6, 1> e = poseError(truth, pose.refined.T_C_T);
  CHECK(e.dot(pose.refined.cov.ldlt().solve(e)) < 22.46);
}

TEST_CASE("a dot-marker board: the vertex order of every marker is resolved by consensus", "[estimate]") {
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  REQUIRE(makeDotGridBoard(3, 3, 0.06, 0.02, 1, &map).ok());
  TargetPoseEstimator est;
  REQUIRE(est.init(16).ok());
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose truth = test::boardFacingPose(0.7 + 0.01 * trial, 0.2 + 0.01 * trial);
    std::vector<MarkerDetection> dets = observe(map, truth, 0.1, &rng);
    // The detector reports a dot marker's corners from an arbitrary start: shift each cyclically.
    for (MarkerDetection& d : dets) {
      const int s = static_cast<int>(rng() % 4);
      MarkerDetection shifted = d;
      for (int c = 0; c < 4; ++c) shifted.corners[c] = d.corners[(c + s) % 4];
      d = shifted;
    }
    TargetPose pose;
    REQUIRE(est.estimate(kCamera, map, dets.data(), static_cast<int>(dets.size()), &pose).ok());
    CHECK(pose.markers_used == 9);
    const Eigen::Matrix<double, 6, 1> e = poseError(truth, pose.refined.T_C_T);
    CHECK(e.dot(pose.refined.cov.ldlt().solve(e)) < 22.46);
  }
}

TEST_CASE("too few map markers is a clear refusal", "[estimate]") {
  MarkerMap map;
  REQUIRE(map.init(8).ok());
  REQUIRE(makeGridBoard(1, 2, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, &map).ok());
  TargetPoseEstimator est;
  REQUIRE(est.init(8).ok());
  TargetPose pose;
  CHECK(est.estimate(kCamera, map, nullptr, 0, &pose).code == StatusCode::kNotFound);
  TargetPoseEstimator uninitialised;
  CHECK(uninitialised.estimate(kCamera, map, nullptr, 0, &pose).code == StatusCode::kInvalidArgument);
}

TEST_CASE("the chi-square quantile of the variance factor's test", "[estimate]") {
  // Tabulated 95 % quantiles.
  CHECK(chiSquare95(10) == Approx(18.307).epsilon(0.005));
  CHECK(chiSquare95(42) == Approx(58.124).epsilon(0.002));
  CHECK(chiSquare95(90) == Approx(113.145).epsilon(0.002));
}

TEST_CASE(
    "corners that scatter twice their reported sigma: the a-posteriori variance factor restores the "
    "covariance",
    "[estimate]") {
  MarkerMap map;
  REQUIRE(map.init(64).ok());
  REQUIRE(makeGridBoard(3, 4, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, &map).ok());
  TargetPoseEstimator est;
  REQUIRE(est.init(64).ok());
  const Pose truth = test::boardFacingPose(0.8, 0.4);
  std::mt19937_64 rng(12);
  constexpr int kTrials = 1000;
  double nees_honest = 0.0, nees_under = 0.0, factor = 0.0;
  int honest_scaled = 0, all_used = 0, n = 0;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<MarkerDetection> dets = observe(map, truth, 0.1, &rng);
    TargetPose tp;
    REQUIRE(est.estimate(kCamera, map, dets.data(), static_cast<int>(dets.size()), &tp).ok());
    honest_scaled += tp.variance_factor > 1.0 ? 1 : 0;
    Eigen::Matrix<double, 6, 1> e = poseError(truth, tp.refined.T_C_T);
    nees_honest += e.dot(tp.refined.cov.ldlt().solve(e));
    // The same corners, reported with half their sigma.
    for (MarkerDetection& d : dets) {
      for (int c = 0; c < 4; ++c) d.corner_sigma_px[c] *= 0.5;
      for (int a = 0; a < 8; ++a) d.corners_cov_px2[a][a] *= 0.25;
    }
    REQUIRE(est.estimate(kCamera, map, dets.data(), static_cast<int>(dets.size()), &tp).ok());
    CHECK(tp.dof == 2 * tp.refined.points - 7);  // the pose's six and the common edge shift
    all_used += tp.markers_used == 12 ? 1 : 0;
    e = poseError(truth, tp.refined.T_C_T);
    nees_under += e.dot(tp.refined.cov.ldlt().solve(e));
    factor += tp.variance_factor;
    ++n;
  }
  CAPTURE(nees_honest / n, nees_under / n, factor / n, honest_scaled, all_used);
  // Scaled before the markers are judged, the under-reported markers are kept as the honest ones are.
  CHECK(all_used >= 0.95 * n);
  // Honest corners fail the test about 5 % of the time, and are then scaled by little.
  CHECK(honest_scaled <= 0.08 * n);
  CHECK(nees_honest / n == Approx(6.0).epsilon(0.1));
  CHECK(factor / n == Approx(4.0).epsilon(0.1));
  CHECK(nees_under / n == Approx(6.0).epsilon(0.1));
}

TEST_CASE(
    "every marker's sides moved out alike (a sharpened image): the edge shift is fitted, the pose and its "
    "covariance stay honest",
    "[estimate]") {
  MarkerMap map;
  REQUIRE(map.init(64).ok());
  REQUIRE(makeGridBoard(2, 3, 0.04, 0.01, DictionaryId::DICT_6X6_250, 0, &map).ok());
  TargetPoseEstimator est;
  REQUIRE(est.init(64).ok());
  // Far and tilted, so that a marker spans ~30 px: a shift of 0.05 px biases the pose by several sigma.
  const Pose truth = test::boardFacingPose(1.2, 0.6);
  constexpr double kSigma = 0.03;
  constexpr double kShift = 0.05;
  std::mt19937_64 rng(21);
  constexpr int kTrials = 1000;
  double nees_fitted = 0.0, nees_ignored = 0.0, shift = 0.0, shift_z2 = 0.0;
  int n = 0;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<MarkerDetection> dets = observe(map, truth, kSigma, &rng);
    // Each side moves out by kShift along its normal: each corner by the edge-shift direction of its quad.
    std::vector<ObservationBlock> quads(dets.size());
    for (std::size_t i = 0; i < dets.size(); ++i) {
      ObservationBlock& q = quads[i];
      q.count = 4;
      q.quad = true;
      for (int c = 0; c < 4; ++c) q.px[c] = {dets[i].corners[c].x, dets[i].corners[c].y};
      Eigen::Vector2d grow[4];
      REQUIRE(edgeShiftDirections(q, grow));
      for (int c = 0; c < 4; ++c) {
        dets[i].corners[c].x += kShift * grow[c].x();
        dets[i].corners[c].y += kShift * grow[c].y();
      }
    }
    TargetPose tp;
    const Status status = est.estimate(kCamera, map, dets.data(), static_cast<int>(dets.size()), &tp);
    INFO(status.detail);
    REQUIRE(status.ok());
    REQUIRE(tp.refined.edge_shift_sigma_px > 0.0);
    const Eigen::Matrix<double, 6, 1> e = poseError(truth, tp.refined.T_C_T);
    nees_fitted += e.dot(tp.refined.cov.ldlt().solve(e));
    shift += tp.refined.edge_shift_px;
    const double z = (tp.refined.edge_shift_px - kShift) / tp.refined.edge_shift_sigma_px;
    shift_z2 += z * z;
    // The same corners refined without the shift: the pose takes it.
    std::vector<ObservationBlock> blocks(dets.size());
    for (std::size_t i = 0; i < dets.size(); ++i) {
      ObservationBlock& b = blocks[i];
      b.count = 4;
      for (int c = 0; c < 4; ++c) {
        b.px[c] = {dets[i].corners[c].x, dets[i].corners[c].y};
        b.p_T[c] = map.cornersT(i)[static_cast<std::size_t>(c)];
      }
      b.cov_px2.topLeftCorner<8, 8>() = kSigma * kSigma * Eigen::Matrix<double, 8, 8>::Identity();
    }
    RefineResult plain;
    REQUIRE(refinePose(kCamera, blocks.data(), static_cast<int>(blocks.size()), tp.refined.T_C_T, {}, &plain)
                .ok());
    CHECK(plain.edge_shift_sigma_px == 0.0);
    const Eigen::Matrix<double, 6, 1> e_plain = poseError(truth, plain.T_C_T);
    nees_ignored += e_plain.dot(plain.cov.ldlt().solve(e_plain));
    ++n;
  }
  CAPTURE(nees_fitted / n, nees_ignored / n, shift / n, shift_z2 / n);
  CHECK(shift / n == Approx(kShift).epsilon(0.05));
  CHECK(shift_z2 / n == Approx(1.0).epsilon(0.15));
  CHECK(nees_fitted / n == Approx(6.0).epsilon(0.12));
  CHECK(nees_ignored / n > 12.0);
}
