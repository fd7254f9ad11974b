// SPDX-License-Identifier: Apache-2.0
#include "pose/ransac.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "ransac_test_scene.hpp"
#include "support/alloc_counter.hpp"

using fidpose::PoseRansac;
using fidpose::RansacOptions;
using fidpose::RansacResult;
using fidpose::test::makeRansacScene;
using fidpose::test::RansacScene;
using fidpose::test::RansacSceneOptions;

namespace {

double rotationErrorDeg(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_true) {
  return Eigen::AngleAxisd(R * R_true.transpose()).angle() * 180.0 / M_PI;
}

RansacResult runOn(PoseRansac& ransac, const RansacScene& s, const RansacOptions& options) {
  return ransac.run(s.correspondences.data(), s.correspondences.size(), &fidpose::test::projectTestPinhole,
                    &s.camera, options);
}

// The pose reprojects the true inliers with an RMS error below 1.5 sigma (a planar board 1-2 m away
// leaves its tilt uncertain by up to a degree at 0.3 px noise, so the reprojection is the sharper test),
// is within 2 degrees and 2 % of the distance; no deliberate outlier is accepted, and >= 95 % of the others
// within 2 sigma of the true pose's projection are (a margin of one sigma to the 3 sigma threshold).
void checkSolved(const PoseRansac& ransac, const RansacResult& r, const RansacScene& s) {
  INFO((r.status.detail ? r.status.detail : "ok"));
  REQUIRE(r.status.ok());
  CHECK(rotationErrorDeg(r.R_C_T, s.R_C_T) < 2.0);
  CHECK((r.t_C_T - s.t_C_T).norm() < 0.02 * s.t_C_T.norm());
  int good = 0, kept = 0;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < s.correspondences.size(); ++i) {
    if (s.outlier[i]) {
      CHECK(ransac.inlierMask()[i] == 0);
      continue;
    }
    const auto& c = s.correspondences[ransac.matchedPointIndex(static_cast<int>(i))];
    const auto& m = s.correspondences[i];
    const Eigen::Vector2d measured(m.pixel.x, m.pixel.y);
    Eigen::Vector2d px, px_true;
    REQUIRE(fidpose::test::projectTestPinhole(&s.camera, r.R_C_T * c.point() + r.t_C_T, &px));
    REQUIRE(fidpose::test::projectTestPinhole(&s.camera, s.R_C_T * c.point() + s.t_C_T, &px_true));
    sum_sq += (px - measured).squaredNorm() / (m.sigma_px * m.sigma_px);
    if ((px_true - measured).norm() <= 2.0 * m.sigma_px) {
      ++good;
      kept += ransac.inlierMask()[i];
    }
  }
  CHECK(kept >= 0.95 * good);
  // Per axis: E[e^2] = 2 sigma^2 for the two coordinates.
  const int true_inliers = static_cast<int>(std::count(s.outlier.begin(), s.outlier.end(), false));
  CHECK(std::sqrt(sum_sq / (2.0 * true_inliers)) < 1.5);
}

}  // namespace

TEST_CASE("RANSAC finds the pose with 30 % outlier corners", "[pose][ransac]") {
  std::mt19937_64 rng(31);
  PoseRansac ransac;
  REQUIRE(ransac.init(64).ok());
  RansacSceneOptions o;
  o.outlier_corner_fraction = 0.3;
  int iterations = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const RansacScene s = makeRansacScene(rng, o);
    const RansacResult r = runOn(ransac, s, {});
    checkSolved(ransac, r, s);
    iterations += r.iterations;
  }
  std::printf("30 %% outlier corners: %.1f iterations on average\n", iterations / 50.0);
}

TEST_CASE("RANSAC rejects whole markers matched to the wrong map marker", "[pose][ransac]") {
  std::mt19937_64 rng(37);
  PoseRansac ransac;
  REQUIRE(ransac.init(64).ok());
  RansacSceneOptions o;
  o.wrong_id_markers = 3;  // 3 of 12 markers, plus 10 % outlier corners
  o.outlier_corner_fraction = 0.1;
  for (int trial = 0; trial < 50; ++trial) {
    const RansacScene s = makeRansacScene(rng, o);
    const RansacResult r = runOn(ransac, s, {});
    checkSolved(ransac, r, s);
  }
}

TEST_CASE("RANSAC resolves the cyclic order of rotation-symmetric dot markers", "[pose][ransac]") {
  std::mt19937_64 rng(41);
  PoseRansac ransac;
  REQUIRE(ransac.init(64).ok());
  SECTION("every marker symmetric, random true shifts") {
    RansacSceneOptions o;
    o.symmetric = true;
    int wrong_shifts = 0, groups = 0;
    for (int trial = 0; trial < 50; ++trial) {
      const RansacScene s = makeRansacScene(rng, o);
      const RansacResult r = runOn(ransac, s, {});
      checkSolved(ransac, r, s);
      REQUIRE(ransac.groupCount() == 12);
      for (int g = 0; g < ransac.groupCount(); ++g) {
        ++groups;
        CHECK(ransac.groups()[g].symmetric);
        if (ransac.groups()[g].shift != s.true_shift[g]) ++wrong_shifts;
        // The pairing helper follows the shift.
        const int first = ransac.groups()[g].first;
        CHECK(ransac.matchedPointIndex(first) == first + s.true_shift[g]);
      }
    }
    CHECK(wrong_shifts == 0);
    std::printf("dot markers: %d of %d shifts wrong\n", wrong_shifts, groups);
  }
  SECTION("symmetric markers with 20 % outlier corners") {
    RansacSceneOptions o;
    o.symmetric = true;
    o.outlier_corner_fraction = 0.2;
    for (int trial = 0; trial < 50; ++trial) {
      const RansacScene s = makeRansacScene(rng, o);
      const RansacResult r = runOn(ransac, s, {});
      checkSolved(ransac, r, s);
      for (int g = 0; g < ransac.groupCount(); ++g)
        if (ransac.groups()[g].inliers >= 2) CHECK(ransac.groups()[g].shift == s.true_shift[g]);
    }
  }
  SECTION("a single dot marker: three of its corners in every shift") {
    RansacSceneOptions o;
    o.symmetric = true;
    o.markers_x = 1;
    o.markers_y = 1;
    o.side_m = 0.15;
    const RansacScene s = makeRansacScene(rng, o);
    const RansacResult r = runOn(ransac, s, {});
    REQUIRE(r.status.ok());
    CHECK(r.inliers == 4);  // the pose is one of the four 90-degree-rotated ones: all fit equally
  }
}

TEST_CASE("RANSAC is deterministic for a seed", "[pose][ransac]") {
  std::mt19937_64 rng(43);
  RansacSceneOptions o;
  o.outlier_corner_fraction = 0.3;
  o.symmetric = true;
  const RansacScene s = makeRansacScene(rng, o);
  PoseRansac a, b;
  REQUIRE(a.init(64).ok());
  REQUIRE(b.init(64).ok());
  RansacOptions opt;
  opt.seed = 12345;
  const RansacResult ra = runOn(a, s, opt);
  const RansacResult ra2 = runOn(a, s, opt);
  const RansacResult rb = runOn(b, s, opt);
  REQUIRE(ra.status.ok());
  CHECK(ra.iterations == rb.iterations);
  CHECK(ra.iterations == ra2.iterations);
  CHECK(ra.R_C_T == rb.R_C_T);
  CHECK(ra.t_C_T == rb.t_C_T);
  CHECK(ra.cost == ra2.cost);
  for (std::size_t i = 0; i < s.correspondences.size(); ++i) CHECK(a.inlierMask()[i] == b.inlierMask()[i]);
}

TEST_CASE("RANSAC allocates nothing after init", "[pose][ransac]") {
  if (!fidpose::test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  std::mt19937_64 rng(47);
  RansacSceneOptions o;
  o.outlier_corner_fraction = 0.3;
  o.symmetric = true;
  const RansacScene s1 = makeRansacScene(rng, o);
  o.symmetric = false;
  const RansacScene s2 = makeRansacScene(rng, o);
  PoseRansac ransac;
  REQUIRE(ransac.init(64).ok());
  fidpose::test::AllocationScope scope;
  const RansacResult r1 = runOn(ransac, s1, {});
  const RansacResult r2 = runOn(ransac, s2, {});
  CHECK(scope.count() == 0);
  CHECK(r1.status.ok());
  CHECK(r2.status.ok());
}

TEST_CASE("RANSAC rejects bad input with a reason", "[pose][ransac]") {
  std::mt19937_64 rng(53);
  RansacScene s = makeRansacScene(rng, {});
  PoseRansac ransac;
  SECTION("before init") { CHECK(runOn(ransac, s, {}).status.code == fidpose::StatusCode::kInvalidArgument); }
  REQUIRE(ransac.init(48).ok());
  SECTION("more correspondences than the capacity") {
    s.correspondences.push_back(s.correspondences.back());
    CHECK(runOn(ransac, s, {}).status.code == fidpose::StatusCode::kCapacityExceeded);
  }
  SECTION("NaN, zero sigma, non-unit bearing") {
    s.correspondences[5].pixel.x = std::nan("");
    CHECK(runOn(ransac, s, {}).status.code == fidpose::StatusCode::kInvalidArgument);
    s = makeRansacScene(rng, {});
    s.correspondences[7].sigma_px = 0.0;
    CHECK(runOn(ransac, s, {}).status.code == fidpose::StatusCode::kInvalidArgument);
    s = makeRansacScene(rng, {});
    s.correspondences[9].bearing_C[2] = 3.0;
    CHECK(runOn(ransac, s, {}).status.code == fidpose::StatusCode::kInvalidArgument);
  }
  SECTION("null projection, bad options") {
    CHECK(ransac.run(s.correspondences.data(), s.correspondences.size(), nullptr, nullptr, {}).status.code ==
          fidpose::StatusCode::kInvalidArgument);
    RansacOptions opt;
    opt.confidence = 1.0;
    CHECK(runOn(ransac, s, opt).status.code == fidpose::StatusCode::kInvalidArgument);
  }
  SECTION("too few correspondences") {
    s.correspondences.resize(2);
    CHECK(runOn(ransac, s, {}).status.code == fidpose::StatusCode::kDegenerate);
  }
  SECTION("only outliers: no pose with enough inliers") {
    RansacSceneOptions o;
    o.outlier_corner_fraction = 1.0;
    s = makeRansacScene(rng, o);
    RansacOptions opt;
    opt.min_inliers = 8;
    const RansacResult r = runOn(ransac, s, opt);
    CHECK(r.status.code == fidpose::StatusCode::kNotFound);
    CHECK(r.iterations == opt.max_iterations);
  }
}
