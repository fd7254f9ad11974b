// SPDX-License-Identifier: Apache-2.0
#include "metrology/consistency.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

using fidpose::Matrix6d;
using fidpose::Vector6d;

namespace {
// A fixed, well-conditioned, correlated covariance (metres and radians scales).
Matrix6d testCovariance(Matrix6d* factor) {
  Matrix6d A;
  A << 1.0, 0.3, 0.0, 0.2, 0.0, 0.1,  //
      0.0, 1.2, 0.4, 0.0, 0.1, 0.0,   //
      0.0, 0.0, 3.0, 0.5, 0.0, 0.2,   //
      0.0, 0.0, 0.0, 1.0, 0.3, 0.0,   //
      0.0, 0.0, 0.0, 0.0, 0.9, -0.4,  //
      0.0, 0.0, 0.0, 0.0, 0.0, 1.5;
  Vector6d scale;
  scale << 1e-3, 1e-3, 1e-3, 2e-3, 2e-3, 2e-3;
  *factor = scale.asDiagonal() * A.transpose();
  return *factor * factor->transpose();
}

std::vector<fidpose::ErrorSample> drawSamples(const Matrix6d& L, const Matrix6d& reported_cov, int n,
                                              std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<fidpose::ErrorSample> samples(static_cast<std::size_t>(n));
  for (auto& s : samples) {
    Vector6d z;
    for (int k = 0; k < 6; ++k) z[k] = normal(rng);
    s.error = L * z;
    s.covariance = reported_cov;
  }
  return samples;
}
}  // namespace

TEST_CASE("errors drawn from their covariance are consistent", "[metrology]") {
  Matrix6d L;
  const Matrix6d cov = testCovariance(&L);
  const auto s = fidpose::summarizeConsistency(drawSamples(L, cov, 20000, 77));
  REQUIRE(s);
  CHECK(s->count == 20000);
  CHECK(s->nees_count == 20000);
  // Mean of chi-square(6): 6, standard error sqrt(12 / 20000) ~ 0.025.
  CHECK(s->mean_nees == Approx(6.0).epsilon(0.03));
  CHECK(s->fraction_inside_95 == Approx(0.95).margin(0.01));
  for (int i = 0; i < 6; ++i) {
    CHECK(s->interval_coverage_95[i] == Approx(0.95).margin(0.01));
    CHECK(s->std_over_mean_sigma[i] == Approx(1.0).epsilon(0.03));
    CHECK(s->rms_over_rms_sigma[i] == Approx(1.0).epsilon(0.03));
    CHECK(s->mean_sigma[i] == Approx(std::sqrt(cov(i, i))).epsilon(1e-12));
    CHECK(std::abs(s->error_mean[i]) < 0.05 * std::sqrt(cov(i, i)));
    for (int j = 0; j < 6; ++j) {
      const double scale = std::sqrt(cov(i, i) * cov(j, j));
      CHECK(std::abs(s->sample_covariance(i, j) - cov(i, j)) < 0.04 * scale);
    }
  }
}

TEST_CASE("an overconfident covariance shows in NEES and the sigma ratio", "[metrology]") {
  Matrix6d L;
  const Matrix6d cov = testCovariance(&L);
  // Reported sigmas half the true ones: NEES x4, dispersion / sigma x2.
  const auto s = fidpose::summarizeConsistency(drawSamples(L, 0.25 * cov, 20000, 78));
  REQUIRE(s);
  CHECK(s->mean_nees == Approx(24.0).epsilon(0.03));
  CHECK(s->fraction_inside_95 < 0.5);
  for (int i = 0; i < 6; ++i) CHECK(s->std_over_mean_sigma[i] == Approx(2.0).epsilon(0.03));
}

TEST_CASE("consistency summary of three hand-made samples", "[metrology]") {
  const Matrix6d cov = 1e-4 * Matrix6d::Identity();  // sigma 0.01 on every axis
  std::vector<fidpose::ErrorSample> samples(3);
  const double x[3] = {0.01, 0.03, -0.01};  // 1, 3, -1 sigma on x; zero elsewhere
  for (int k = 0; k < 3; ++k) {
    samples[static_cast<std::size_t>(k)].error = Vector6d::Zero();
    samples[static_cast<std::size_t>(k)].error[0] = x[k];
    samples[static_cast<std::size_t>(k)].covariance = cov;
  }
  const auto s = fidpose::summarizeConsistency(samples);
  REQUIRE(s);
  CHECK(s->mean_nees == Approx(11.0 / 3).epsilon(1e-12));               // NEES 1, 9, 1
  CHECK(s->fraction_inside_95 == 1.0);                                  // all below 12.59
  CHECK(s->interval_coverage_95[0] == Approx(2.0 / 3).epsilon(1e-12));  // 3 sigma misses
  CHECK(s->interval_coverage_95[1] == 1.0);
  CHECK(s->error_mean[0] == Approx(0.01).epsilon(1e-12));
  CHECK(s->error_std[0] == Approx(0.02).epsilon(1e-12));  // deviations 0, 0.02, -0.02
  CHECK(s->error_rms[0] == Approx(0.01 * std::sqrt(11.0 / 3)).epsilon(1e-12));
  CHECK(s->std_over_mean_sigma[0] == Approx(2.0).epsilon(1e-12));
  CHECK(s->rms_over_rms_sigma[0] == Approx(std::sqrt(11.0 / 3)).epsilon(1e-12));
  CHECK(s->std_over_mean_sigma[3] == 0.0);
  CHECK(s->sample_covariance(0, 0) == Approx(4e-4).epsilon(1e-12));
}

TEST_CASE("consistency summary with unusable covariances and invalid input", "[metrology]") {
  const Matrix6d cov = 1e-4 * Matrix6d::Identity();
  std::vector<fidpose::ErrorSample> samples(3);
  for (auto& s : samples) {
    s.error = Vector6d::Constant(0.01);
    s.covariance = cov;
  }
  samples[1].covariance(5, 5) = 0.0;  // singular: no NEES, axis 5 left out
  auto s = fidpose::summarizeConsistency(samples);
  REQUIRE(s);
  CHECK(s->nees_count == 2);
  CHECK(s->mean_nees == Approx(6.0).epsilon(1e-12));
  CHECK(s->interval_coverage_95[5] == 1.0);
  CHECK(s->mean_sigma[5] == Approx(0.01).epsilon(1e-12));
  for (auto& x : samples) x.covariance(5, 5) = 0.0;
  s = fidpose::summarizeConsistency(samples);
  REQUIRE(s);
  CHECK(s->nees_count == 0);
  CHECK(std::isnan(s->mean_nees));
  CHECK(std::isnan(s->interval_coverage_95[5]));
  CHECK(s->interval_coverage_95[4] == 1.0);

  CHECK_FALSE(fidpose::summarizeConsistency({samples[0]}));
  samples[2].error[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(fidpose::summarizeConsistency(samples));
}
