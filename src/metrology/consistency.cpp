// SPDX-License-Identifier: Apache-2.0
#include "metrology/consistency.hpp"

#include <cmath>
#include <limits>

namespace fidpose {

std::optional<ConsistencySummary> summarizeConsistency(const std::vector<ErrorSample>& samples) {
  if (samples.size() < 2) return std::nullopt;
  for (const ErrorSample& s : samples) {
    if (!s.error.allFinite()) return std::nullopt;
  }
  constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();
  ConsistencySummary out;
  out.count = samples.size();
  const double n = static_cast<double>(samples.size());

  double nees_sum = 0.0;
  std::size_t inside = 0;
  Vector6d hits = Vector6d::Zero(), axis_count = Vector6d::Zero();
  Vector6d sigma_sum = Vector6d::Zero(), variance_sum = Vector6d::Zero();
  for (const ErrorSample& s : samples) {
    const CovarianceCheck check = checkCovariance(s.error, s.covariance);
    if (check.nees) {
      ++out.nees_count;
      nees_sum += *check.nees;
      if (*check.inside_95_ellipsoid) ++inside;
    }
    for (int i = 0; i < 6; ++i) {
      const std::optional<bool>& hit = check.inside_95_interval[static_cast<std::size_t>(i)];
      if (!hit) continue;  // the variance is not finite and positive
      axis_count[i] += 1.0;
      if (*hit) hits[i] += 1.0;
      sigma_sum[i] += std::sqrt(s.covariance(i, i));
      variance_sum[i] += s.covariance(i, i);
    }
    out.error_mean += s.error;
  }
  out.error_mean /= n;
  if (out.nees_count > 0) {
    out.mean_nees = nees_sum / static_cast<double>(out.nees_count);
    out.fraction_inside_95 = static_cast<double>(inside) / static_cast<double>(out.nees_count);
  } else {
    out.mean_nees = out.fraction_inside_95 = kNotAvailable;
  }

  Vector6d sum_sq = Vector6d::Zero();
  for (const ErrorSample& s : samples) {
    const Vector6d d = s.error - out.error_mean;
    out.sample_covariance += d * d.transpose();
    sum_sq += s.error.cwiseProduct(s.error);
  }
  out.sample_covariance /= n - 1.0;
  out.error_std = out.sample_covariance.diagonal().cwiseSqrt();
  out.error_rms = (sum_sq / n).cwiseSqrt();

  for (int i = 0; i < 6; ++i) {
    if (axis_count[i] == 0.0) {
      out.interval_coverage_95[i] = out.mean_sigma[i] = out.rms_sigma[i] = kNotAvailable;
      out.std_over_mean_sigma[i] = out.rms_over_rms_sigma[i] = kNotAvailable;
      continue;
    }
    out.interval_coverage_95[i] = hits[i] / axis_count[i];
    out.mean_sigma[i] = sigma_sum[i] / axis_count[i];
    out.rms_sigma[i] = std::sqrt(variance_sum[i] / axis_count[i]);
    out.std_over_mean_sigma[i] = out.error_std[i] / out.mean_sigma[i];
    out.rms_over_rms_sigma[i] = out.error_rms[i] / out.rms_sigma[i];
  }
  return out;
}

}  // namespace fidpose
