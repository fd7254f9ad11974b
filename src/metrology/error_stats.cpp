// SPDX-License-Identifier: Apache-2.0
#include "metrology/error_stats.hpp"

#include <algorithm>
#include <cmath>

namespace fidpose {

std::optional<AxisStats> axisStats(const std::vector<double>& values) {
  AxisStats s;
  double sum = 0.0, sum_sq = 0.0;
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    if (s.count == 0) {
      s.min = s.max = x;
    } else {
      s.min = std::min(s.min, x);
      s.max = std::max(s.max, x);
    }
    ++s.count;
    sum += x;
    sum_sq += x * x;
  }
  if (s.count == 0) return std::nullopt;
  const double n = static_cast<double>(s.count);
  s.mean = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  s.max_abs = std::max(std::abs(s.min), std::abs(s.max));
  if (s.count >= 2) {
    // Second pass about the mean: the one-pass formula loses digits when the mean dominates the spread.
    double dev_sq = 0.0;
    for (double x : values) {
      if (std::isfinite(x)) dev_sq += (x - s.mean) * (x - s.mean);
    }
    s.std_dev = std::sqrt(dev_sq / (n - 1.0));
  }
  return s;
}

}  // namespace fidpose
