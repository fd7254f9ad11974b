// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace fidpose {

/// Summary of one axis of an error series (units those of the series: metres, radians, ...).
struct AxisStats {
  std::size_t count = 0;  ///< finite values summarised (non-finite ones are skipped)
  double mean = 0.0;
  std::optional<double> std_dev;  ///< sample standard deviation (n - 1); empty for a single value
  double rms = 0.0;               ///< sqrt(mean of x^2), the dispersion about zero
  double max_abs = 0.0;           ///< max |x|
  double min = 0.0;
  double max = 0.0;
};

/// The summary of the finite values of `values` (NaN and infinities, i.e. not-available entries, are
/// skipped and not counted). Empty when no value is finite.
std::optional<AxisStats> axisStats(const std::vector<double>& values);

/// axisStats of each component of a series of fixed-size vectors (e.g. per-frame position errors
/// [x, y, z] or 6-vector errors).
template <int N>
std::array<std::optional<AxisStats>, N> perAxisStats(const std::vector<Eigen::Matrix<double, N, 1>>& series) {
  std::array<std::optional<AxisStats>, N> out;
  std::vector<double> column(series.size());
  for (int axis = 0; axis < N; ++axis) {
    for (std::size_t i = 0; i < series.size(); ++i) column[i] = series[i][axis];
    out[static_cast<std::size_t>(axis)] = axisStats(column);
  }
  return out;
}

}  // namespace fidpose
