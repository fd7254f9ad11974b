// SPDX-License-Identifier: Apache-2.0
#include "metrology/correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fidpose {

namespace {

// The number of pairs with both members finite.
std::size_t finitePairs(const std::vector<double>& x, const std::vector<double>& y) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) ++n;
  }
  return n;
}

}  // namespace

std::optional<double> pearson(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return std::nullopt;
  const std::size_t count = finitePairs(x, y);
  if (count < 3) return std::nullopt;
  const double n = static_cast<double>(count);
  double mean_x = 0.0, mean_y = 0.0, max_abs_x = 0.0, max_abs_y = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    mean_x += x[i];
    mean_y += y[i];
    max_abs_x = std::max(max_abs_x, std::abs(x[i]));
    max_abs_y = std::max(max_abs_y, std::abs(y[i]));
  }
  mean_x /= n;
  mean_y /= n;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double dx = x[i] - mean_x, dy = y[i] - mean_y;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  // A constant series leaves only rounding in its deviations (the mean of equal values need not be exactly
  // that value); its r would be noise. Zero variance: rms deviation at most 1e-12 of the largest |value|.
  const auto flat = [n](double s, double max_abs) { return !(std::sqrt(s / n) > 1e-12 * max_abs); };
  if (flat(sxx, max_abs_x) || flat(syy, max_abs_y)) return std::nullopt;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

std::optional<std::vector<CorrelationRow>> correlationTable(const std::vector<NamedSeries>& quantities,
                                                            const std::vector<NamedSeries>& parameters) {
  if (quantities.empty()) return std::vector<CorrelationRow>{};
  const std::size_t frames = quantities.front().values.size();
  for (const NamedSeries& s : quantities) {
    if (s.values.size() != frames) return std::nullopt;
  }
  for (const NamedSeries& s : parameters) {
    if (s.values.size() != frames) return std::nullopt;
  }

  // The inverses, once per parameter: 1/x, not available where x is 0 or not available.
  constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> inverses(parameters.size());
  for (std::size_t p = 0; p < parameters.size(); ++p) {
    inverses[p].reserve(frames);
    for (double x : parameters[p].values) {
      inverses[p].push_back(std::isfinite(x) && x != 0.0 ? 1.0 / x : kNotAvailable);
    }
  }

  std::vector<CorrelationRow> rows;
  rows.reserve(quantities.size());
  for (const NamedSeries& q : quantities) {
    CorrelationRow row;
    row.quantity = q.name;
    for (std::size_t p = 0; p < parameters.size(); ++p) {
      CorrelationEntry entry;
      entry.parameter = parameters[p].name;
      const std::optional<double> direct = pearson(parameters[p].values, q.values);
      const std::optional<double> inverse = pearson(inverses[p], q.values);
      if (inverse && (!direct || std::abs(*inverse) > std::abs(*direct))) {
        entry.inverse = true;
        entry.r = inverse;
        entry.pairs = finitePairs(inverses[p], q.values);
      } else if (direct) {
        entry.r = direct;
        entry.pairs = finitePairs(parameters[p].values, q.values);
      }
      row.entries.push_back(entry);
    }
    std::stable_sort(row.entries.begin(), row.entries.end(),
                     [](const CorrelationEntry& a, const CorrelationEntry& b) {
                       if (!b.r) return a.r.has_value();
                       if (!a.r) return false;
                       return std::abs(*a.r) > std::abs(*b.r);
                     });
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace fidpose
