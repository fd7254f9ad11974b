// SPDX-License-Identifier: Apache-2.0
#include "pose/p3p.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "p3p_test_util.hpp"

using Eigen::Matrix3d;
using Eigen::Vector3d;
using fidpose::P3PSolutions;
using fidpose::solveP3P;
using fidpose::StatusCode;

namespace {

// Relative error of a solution against the truth: max of |R - R_true|_F / |R_true|_F and
// |t - t_true| / max(|t_true|, mean depth).
double relativeError(const fidpose::P3PSolution& s, const fidpose::test::P3PProblem& pb) {
  const double depth = (pb.R_C_T * pb.points_T[0] + pb.t_C_T).norm();
  const double er = (s.R_C_T - pb.R_C_T).norm() / std::sqrt(3.0);
  const double et = (s.t_C_T - pb.t_C_T).norm() / std::max(pb.t_C_T.norm(), depth);
  return std::max(er, et);
}

double bestError(const P3PSolutions& sols, const fidpose::test::P3PProblem& pb) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < sols.count; ++i) best = std::min(best, relativeError(sols.solutions[i], pb));
  return best;
}

}  // namespace

TEST_CASE("P3P finds the true pose among its solutions on 100000 random configurations", "[pose][p3p]") {
  std::mt19937_64 rng(20240601);
  constexpr int kTrials = 100000;
  int found = 0, total_solutions = 0, ok_status = 0;
  double worst_residual = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const fidpose::test::P3PProblem pb = fidpose::test::randomP3PProblem(rng);
    P3PSolutions sols;
    const fidpose::Status st = solveP3P(pb.bearings_C, pb.points_T, &sols);
    if (st.ok()) ++ok_status;
    total_solutions += sols.count;
    if (bestError(sols, pb) <= 1e-6) ++found;
    for (int i = 0; i < sols.count; ++i) {
      const auto& s = sols.solutions[i];
      // Every returned solution is a proper rotation with the points in front.
      REQUIRE((s.R_C_T * s.R_C_T.transpose() - Matrix3d::Identity()).norm() < 1e-6);
      REQUIRE(s.R_C_T.determinant() > 0.0);
      for (int k = 0; k < 3; ++k) REQUIRE((s.R_C_T * pb.points_T[k] + s.t_C_T).dot(pb.bearings_C[k]) > 0.0);
      worst_residual = std::max(worst_residual, s.residual);
    }
  }
  const double rate = static_cast<double>(found) / kTrials;
  std::printf(
      "P3P: true pose within 1e-6 in %d of %d configurations (%.4f %%), %.3f solutions on average, "
      "%d solved, worst residual %.3g\n",
      found, kTrials, 100.0 * rate, static_cast<double>(total_solutions) / kTrials, ok_status,
      worst_residual);
  CHECK(rate >= 0.999);
}

TEST_CASE("P3P returns every solution of a problem with four", "[pose][p3p]") {
  // An equilateral triangle seen from its axis: the classic configuration with several solutions.
  // Search random configurations for one with 4 solutions and check each reprojects exactly.
  std::mt19937_64 rng(17);
  int with_four = 0;
  for (int trial = 0; trial < 20000 && with_four < 50; ++trial) {
    const fidpose::test::P3PProblem pb = fidpose::test::randomP3PProblem(rng);
    P3PSolutions sols;
    solveP3P(pb.bearings_C, pb.points_T, &sols);
    if (sols.count != 4) continue;
    ++with_four;
    for (int i = 0; i < 4; ++i) {
      const auto& s = sols.solutions[i];
      for (int k = 0; k < 3; ++k) {
        const Vector3d p = s.R_C_T * pb.points_T[k] + s.t_C_T;
        REQUIRE((p.normalized() - pb.bearings_C[k]).norm() < 1e-8);
      }
      for (int j = 0; j < i; ++j)
        REQUIRE((sols.solutions[j].R_C_T - s.R_C_T).norm() + (sols.solutions[j].t_C_T - s.t_C_T).norm() >
                1e-9);
    }
  }
  CHECK(with_four > 0);
}

TEST_CASE("P3P rejects degenerate and invalid input without solutions", "[pose][p3p]") {
  std::mt19937_64 rng(99);
  fidpose::test::P3PProblem pb = fidpose::test::randomP3PProblem(rng);
  P3PSolutions sols;
  sols.count = 3;  // must be reset
  SECTION("collinear points") {
    pb.points_T[2] = pb.points_T[0] + 0.37 * (pb.points_T[1] - pb.points_T[0]);
    const fidpose::Status st = solveP3P(pb.bearings_C, pb.points_T, &sols);
    CHECK(st.code == StatusCode::kDegenerate);
    CHECK(sols.count == 0);
    CHECK(st.detail != nullptr);
  }
  SECTION("nearly collinear points (height 1e-8 of the side)") {
    const Vector3d dir = pb.points_T[1] - pb.points_T[0];
    const Vector3d off = dir.unitOrthogonal() * 1e-8 * dir.norm();
    pb.points_T[2] = pb.points_T[0] + 0.5 * dir + off;
    CHECK(solveP3P(pb.bearings_C, pb.points_T, &sols).code == StatusCode::kDegenerate);
    CHECK(sols.count == 0);
  }
  SECTION("coincident points") {
    pb.points_T[1] = pb.points_T[0];
    CHECK(solveP3P(pb.bearings_C, pb.points_T, &sols).code == StatusCode::kDegenerate);
    CHECK(sols.count == 0);
  }
  SECTION("coincident bearings") {
    pb.bearings_C[2] = pb.bearings_C[0];
    CHECK(solveP3P(pb.bearings_C, pb.points_T, &sols).code == StatusCode::kDegenerate);
    CHECK(sols.count == 0);
  }
  SECTION("NaN and infinite input") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    auto bad = pb;
    bad.bearings_C[1].y() = nan;
    CHECK(solveP3P(bad.bearings_C, bad.points_T, &sols).code == StatusCode::kInvalidArgument);
    bad = pb;
    bad.points_T[2].z() = nan;
    CHECK(solveP3P(bad.bearings_C, bad.points_T, &sols).code == StatusCode::kInvalidArgument);
    bad = pb;
    bad.points_T[0].x() = inf;
    CHECK(solveP3P(bad.bearings_C, bad.points_T, &sols).code == StatusCode::kInvalidArgument);
    CHECK(sols.count == 0);
  }
  SECTION("bearings that are not unit vectors") {
    pb.bearings_C[0] *= 2.0;
    CHECK(solveP3P(pb.bearings_C, pb.points_T, &sols).code == StatusCode::kInvalidArgument);
    CHECK(sols.count == 0);
  }
  SECTION("a point behind the camera: no returned solution is the true one, all have positive depths") {
    // The ray of a pinhole pixel of a point behind the camera points away from it.
    int rejected_truth = 0;
    for (int trial = 0; trial < 1000; ++trial) {
      auto p = fidpose::test::randomP3PProblem(rng);
      p.bearings_C[1] = -p.bearings_C[1];
      const fidpose::Status st = solveP3P(p.bearings_C, p.points_T, &sols);
      if (!st.ok()) {
        CHECK(st.code == StatusCode::kNotFound);
        CHECK(sols.count == 0);
      }
      if (bestError(sols, p) > 1e-3) ++rejected_truth;
      for (int i = 0; i < sols.count; ++i)
        for (int k = 0; k < 3; ++k) REQUIRE(sols.solutions[i].depths[k] > 0.0);
    }
    CHECK(rejected_truth == 1000);
  }
}
