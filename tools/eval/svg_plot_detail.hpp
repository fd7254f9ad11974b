// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internals shared by the files of svg_plot.hpp; not part of its interface.

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "tools/eval/svg_plot.hpp"

namespace fidpose::tools::detail {

constexpr double kMaxPixel = 1e6;     // coordinates of far-off points are clamped (the clip path hides them)
constexpr double kCharWidthPx = 6.2;  // mean advance of an 11 px sans-serif character, for layout
constexpr double kLegendRowPx = 16.0;

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

/// Pixel rectangle of the data area, the data ranges it shows, ticks and legend placement.
struct Layout {
  double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
  Range x, y;
  std::vector<double> x_ticks, y_ticks;
  std::vector<std::string> x_labels, y_labels;
  double legend_top = 0.0;
  bool has_data = false;

  [[nodiscard]] double px(double v) const {
    return std::clamp(left + (v - x.lo) / (x.hi - x.lo) * width, -kMaxPixel, kMaxPixel);
  }
  [[nodiscard]] double py(double v) const {
    return std::clamp(top + height - (v - y.lo) / (y.hi - y.lo) * height, -kMaxPixel, kMaxPixel);
  }
};

/// A legend entry of a plot and where it goes (x in pixels, row from the top of the legend).
struct LegendEntry {
  enum class Kind { kLine, kScatter, kBand } kind;
  std::string label;
  std::string colour;
  bool dashed = false;
  double size = 0.0;  // line width or marker radius
  double x = 0.0, row = 0.0;
};

/// Appends a pixel value with at most two decimals and no trailing zeros.
void appendNum(std::string& out, double v);
/// A pixel value as appendNum writes it.
std::string num(double v);
/// The layout width of a text in pixels (11 px font; UTF-8 sequences count as one character).
double textWidth(std::string_view text);
/// The given colour (escaped) or, when empty, the palette colour of `palette_index`.
std::string colourOf(const std::string& given, int palette_index);
/// Appends a <text> element at (x, y) px with extra `attributes` (each with a leading space).
void appendText(std::string& out, double x, double y, const char* attributes, std::string_view text);

/// The legend entries of a plot: lines, scatter series, then bands that have a label.
std::vector<LegendEntry> legendEntries(const Plot& plot);
/// Places legend entries in rows from `left` to `right` px; returns the number of rows.
int placeLegend(std::vector<LegendEntry>& entries, double left, double right);
void appendLegend(std::string& out, const std::vector<LegendEntry>& legend, const Layout& l);
/// The grid lines at the ticks and a darker zero line.
void appendGrid(std::string& out, const Layout& l);
/// The layers of svg_plot.hpp in a laid-out panel, each in its colour.
void appendBand(std::string& out, const Band& b, const std::string& colour, const Layout& l);
void appendLine(std::string& out, const LineSeries& s, const std::string& colour, const Layout& l);
void appendScatter(std::string& out, const ScatterSeries& s, const std::string& colour, const Layout& l);
void appendReference(std::string& out, const ReferenceLine& r, const Layout& l);

/// Widens a range of zero (or numerically negligible) width, or a reversed one, to v ± 10% of |v| about
/// its centre v, or ±1 around zero; leaves a proper range unchanged. Data units.
void widenDegenerate(double& lo, double& hi);

}  // namespace fidpose::tools::detail
