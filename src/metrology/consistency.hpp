// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "metrology/pose_errors.hpp"

namespace fidpose {

/// One estimate's error and covariance, both in the convention of DESIGN.md (PoseErrors::error and the
/// covariance the estimator reported with it).
struct ErrorSample {
  Vector6d error = Vector6d::Zero();
  Matrix6d covariance = Matrix6d::Identity();
};

/// How honest a set of covariances is about their errors (a Monte Carlo run or a test sequence), per axis
/// [x, y, z (metres); rx, ry, rz (radians)] in DESIGN.md's convention. NaN marks an entry not available.
struct ConsistencySummary {
  std::size_t count = 0;       ///< samples
  std::size_t nees_count = 0;  ///< samples whose covariance gave a NEES (checkCovariance)
  /// Mean NEES over those samples; 6 for a consistent estimator (6 dof).
  double mean_nees = 0.0;
  /// Fraction of those samples inside their 95 % ellipsoid; 0.95 when consistent.
  double fraction_inside_95 = 0.0;
  /// Per axis: fraction of the samples with |e_i| <= 1.96 sigma_i, over those whose variance is positive.
  Vector6d interval_coverage_95 = Vector6d::Zero();
  Vector6d error_mean = Vector6d::Zero();  ///< mean error (bias)
  /// Sample standard deviation (n - 1) of the errors about their mean: the actual dispersion.
  Vector6d error_std = Vector6d::Zero();
  Vector6d error_rms = Vector6d::Zero();   ///< RMS of the errors about zero (bias included)
  Vector6d mean_sigma = Vector6d::Zero();  ///< mean of the propagated sigmas sqrt(cov_ii)
  /// sqrt of the mean propagated variance: the sigma that an RMS should match when the sigmas vary.
  Vector6d rms_sigma = Vector6d::Zero();
  Vector6d std_over_mean_sigma = Vector6d::Zero();  ///< error_std / mean_sigma; 1 when consistent
  Vector6d rms_over_rms_sigma = Vector6d::Zero();   ///< error_rms / rms_sigma; 1 when consistent, unbiased
  /// Sample covariance (n - 1) of the errors, 6x6.
  Matrix6d sample_covariance = Matrix6d::Zero();
};

/// The consistency summary of `samples`. Empty when fewer than two samples are given or an error is not
/// finite. A covariance that is not usable (checkCovariance) leaves its sample out of the NEES and
/// ellipsoid figures, and an axis with a non-positive or non-finite variance out of that axis's coverage
/// and sigmas (mean_nees and fraction_inside_95 are NaN when no covariance is usable).
std::optional<ConsistencySummary> summarizeConsistency(const std::vector<ErrorSample>& samples);

}  // namespace fidpose
