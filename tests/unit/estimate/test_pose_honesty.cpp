// SPDX-License-Identifier: Apache-2.0
// Statistical honesty of the reported pose covariance, end to end: rendered images (4x supersampled, the
// standard sensor) through the real detector and the pose stage, 2000 noise realisations per case. For
// each case: mean NEES within 10 % of 6, the truth inside the 95 % ellipsoid in 93-97 % of trials, the
// RMS error of every axis within 1.15 times the Cramer-Rao bound of the corner noise the detector really
// produced (rendered_pose_trials.hpp says how the bound is computed), the detector's reported corner sigma
// within 15 % of its actual scatter, and a single marker never confidently flipped: a pose in the wrong
// branch of the planar ambiguity, outside its own 99.9 % ellipsoid, must carry the ambiguous flag.
#include <catch2/catch.hpp>

#include "rendered_pose_trials.hpp"

using namespace fidpose;

namespace {

constexpr int kTrials = 2000;

void checkHonest(const test::HonestyCase& c, std::uint64_t seed) {
  const test::HonestyStats s = test::runHonestyCase(c, kTrials, seed);
  const double tail = static_cast<double>(s.confidently_wrong) / s.estimated;
  const double sigma_ratio = s.mean_reported_corner_sigma_px / s.actual_corner_sigma_px;
  CAPTURE(c.board, c.distance_m, c.tilt_deg, s.estimated, s.mean_nees, s.coverage95, s.ambiguous, s.flips,
          s.confidently_wrong, s.ambiguous_wrong, s.mean_reported_corner_sigma_px, s.actual_corner_sigma_px,
          s.corner_bias_px);
  CAPTURE(s.rms_error.transpose(), s.crb_sigma.transpose(), s.worstRmsOverCrb());
  REQUIRE(s.markers_rendered == (c.board ? 12 : 1));
  CHECK(s.estimated >= 0.99 * kTrials);
  CHECK(s.mean_nees == Approx(6.0).epsilon(0.10));
  CHECK(s.coverage95 >= 0.93);
  CHECK(s.coverage95 <= 0.97);
  CHECK(s.worstRmsOverCrb() <= 1.15);
  CHECK(sigma_ratio == Approx(1.0).epsilon(0.15));
  CHECK(s.confident_flips == 0);
  // Outside the 99.9 % ellipsoid without the flag: 0.1 % for a Gaussian; a heavier tail is dishonest.
  CHECK(tail <= 0.005);
}

}  // namespace

TEST_CASE("rendered honesty: 12-marker board at 0.5 m facing the camera", "[estimate][honesty]") {
  checkHonest({true, 0.5, 0.0}, 100000);
}

TEST_CASE("rendered honesty: 12-marker board at 0.5 m tilted 45 degrees", "[estimate][honesty]") {
  checkHonest({true, 0.5, 45.0}, 200000);
}

TEST_CASE("rendered honesty: 12-marker board at 2 m facing the camera", "[estimate][honesty]") {
  checkHonest({true, 2.0, 0.0}, 300000);
}

TEST_CASE("rendered honesty: 12-marker board at 2 m tilted 45 degrees", "[estimate][honesty]") {
  checkHonest({true, 2.0, 45.0}, 400000);
}

TEST_CASE("rendered honesty: single marker at 0.3 m facing the camera", "[estimate][honesty]") {
  checkHonest({false, 0.3, 0.0}, 500000);
}

TEST_CASE("rendered honesty: single marker at 0.3 m tilted 45 degrees", "[estimate][honesty]") {
  checkHonest({false, 0.3, 45.0}, 600000);
}

TEST_CASE("rendered honesty: single marker at 1 m facing the camera", "[estimate][honesty]") {
  checkHonest({false, 1.0, 0.0}, 700000);
}

TEST_CASE("rendered honesty: single marker at 1 m tilted 45 degrees", "[estimate][honesty]") {
  checkHonest({false, 1.0, 45.0}, 800000);
}
