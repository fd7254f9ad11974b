// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace fidpose {

/// Pearson's correlation coefficient r of the pairs (x_i, y_i), in [-1, 1]. Pairs with a non-finite
/// member (NaN marks not-available) are skipped. Empty when the series differ in length, fewer than 3
/// pairs remain, or either series has (numerically) zero variance over the remaining pairs.
std::optional<double> pearson(const std::vector<double>& x, const std::vector<double>& y);

/// A named per-frame series: an influencing parameter ("alpha", "LongZ", ...) or a measured quantity
/// ("RE", "RU", "PE", "PU"). NaN marks a frame where the value is not available.
struct NamedSeries {
  std::string name;
  std::vector<double> values;
};

/// One entry of a correlation row: a parameter, or its inverse, and its r with the row's quantity.
struct CorrelationEntry {
  std::string parameter;    ///< the parameter's name
  bool inverse = false;     ///< r is that of 1/parameter
  std::optional<double> r;  ///< empty when neither the parameter nor its inverse gives an r
  std::size_t pairs = 0;    ///< the frames that entered r

  /// "1/alpha" or "alpha".
  std::string label() const { return inverse ? "1/" + parameter : parameter; }
};

/// One row of the correlation table: a quantity and its entries sorted by |r| descending (entries
/// without r last, ties in input order).
struct CorrelationRow {
  std::string quantity;
  std::vector<CorrelationEntry> entries;
};

/// The spacecraft marker-mapping paper's correlation table (spacecraft_correlations.md): for each
/// quantity (a row, in input order) and each parameter, r of the quantity with the parameter and with its
/// inverse 1/x (frames where x is 0 or not available skipped), keeping the one of larger |r| (the direct
/// one on a tie). Empty when a series' length differs from that of the first quantity.
std::optional<std::vector<CorrelationRow>> correlationTable(const std::vector<NamedSeries>& quantities,
                                                            const std::vector<NamedSeries>& parameters);

}  // namespace fidpose
