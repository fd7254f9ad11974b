// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fidpose::tools {

/// A polyline through (x[i], y[i]) in the given order. A point with a non-finite coordinate is skipped and
/// breaks the line there (each finite run is drawn as its own polyline; a lone point as a dot).
struct LineSeries {
  std::vector<double> x;
  std::vector<double> y;
  std::string label;   ///< legend text; no legend entry when empty
  std::string colour;  ///< any SVG colour ("#0072b2", "black"); empty: the palette colour of its index
  bool dashed = false;
  double width_px = 1.5;  ///< stroke width
};

/// A filled region between lo[i] and hi[i] along x[i] (e.g. a ±2σ band around an error), drawn
/// semi-transparent beneath the lines. Non-finite x, lo or hi break the band into separate regions.
struct Band {
  std::vector<double> x;
  std::vector<double> lo;
  std::vector<double> hi;
  std::string label;   ///< legend text; no legend entry when empty
  std::string colour;  ///< empty: the palette colour of its index (band i matches line i)
  double opacity = 0.2;
};

/// Markers (filled circles) at (x[i], y[i]); non-finite points are skipped.
struct ScatterSeries {
  std::vector<double> x;
  std::vector<double> y;
  std::string label;   ///< legend text; no legend entry when empty
  std::string colour;  ///< empty: the palette colour after those of the lines
  double radius_px = 2.5;
};

/// A horizontal line across the whole plot at data value y (a limit, a target, zero), labelled at its
/// right end. It counts towards the automatic y range.
struct ReferenceLine {
  double y = 0.0;
  std::string label;
  std::string colour = "#555555";
  bool dashed = true;
};

/// One axis: its title and how its range is chosen.
struct Axis {
  std::string label;
  std::optional<double> min;  ///< fixed lower end (data units); automatic from the data when unset
  std::optional<double> max;  ///< fixed upper end (data units); automatic from the data when unset
  bool include_zero = false;  ///< the automatic range reaches to zero
  double padding = 0.04;      ///< fraction of the data span added beyond each automatic end
};

/// A 2-D chart written as a standalone SVG document. Layers are drawn bands first, then reference
/// lines, lines and scatter series on top, each kind in the order added; the legend lists lines, scatter
/// series and bands that have a label.
///
///     Plot p("x error", "frame", "error [mm]");
///     p.addBand(frame, minus_2sigma, plus_2sigma, "±2σ");
///     p.addLine(frame, x_error_mm, "x error");
///     p.addReference(0.0, "");
///     std::string svg = p.svg();
struct Plot {
  Plot() = default;
  Plot(std::string title_text, std::string x_label, std::string y_label);

  std::string title;
  Axis x;
  Axis y;
  int width_px = 720;
  int height_px = 300;
  std::vector<Band> bands;
  std::vector<LineSeries> lines;
  std::vector<ScatterSeries> scatters;
  std::vector<ReferenceLine> references;

  /// Appends a line series; returns it for further settings (colour, dash, width).
  LineSeries& addLine(std::vector<double> xs, std::vector<double> ys, std::string label = {},
                      std::string colour = {}, bool dashed = false);
  /// Appends a band between lo and hi; returns it for further settings.
  Band& addBand(std::vector<double> xs, std::vector<double> lo, std::vector<double> hi,
                std::string label = {}, std::string colour = {});
  /// Appends a scatter series; returns it for further settings.
  ScatterSeries& addScatter(std::vector<double> xs, std::vector<double> ys, std::string label = {},
                            std::string colour = {}, double radius_px = 2.5);
  /// Appends a horizontal reference line at data value y_value.
  ReferenceLine& addReference(double y_value, std::string label = {});

  /// The chart as an SVG document. A plot without any finite point still gives a valid document that
  /// says "no data". Deterministic: the same plot gives the same bytes. Throws ToolError on inconsistent
  /// input (series vectors of different lengths, a fixed range with min >= max, a size under 160x100 px).
  [[nodiscard]] std::string svg() const;
};

/// Several plots stacked top to bottom in one SVG document (each keeps its own height; the document is as
/// wide as the widest). With share_x, every panel uses the union of the panels' x ranges (each found as
/// for the panel alone) and the same left margin, so that the x axes line up (e.g. x/y/z error panels over
/// the same frames). Throws ToolError as Plot::svg does, or when there is no panel.
std::string stackPlots(const std::vector<Plot>& panels, bool share_x = true);

/// "Nice" tick positions inside [lo, hi] (the ends swapped if given reversed): multiples of a step of
/// 1, 2 or 5 x 10^k, 4 to 8 of them (as near 6 as possible; 3 or 9 for the rare range no step fits). A
/// zero-width range is widened first (v ± 10% of |v|, or ±1 around 0). Empty when lo or hi is not finite.
std::vector<double> niceTicks(double lo, double hi);

/// Compact labels for ticks spaced evenly (as niceTicks gives): as many decimals as the spacing needs, no
/// trailing zeros ("0", "0.2", "-1.5"), exponent form ("2e-6", "1.5e+7" written "1.5e7") when the
/// largest magnitude is at least 1e6 or below 1e-3.
std::vector<std::string> tickLabels(const std::vector<double>& ticks);

/// Text made safe for XML character data and attribute values: & < > " ' as entities; control characters
/// other than tab, newline and carriage return (not allowed in XML 1.0) become '?'.
std::string xmlEscape(std::string_view text);

}  // namespace fidpose::tools
