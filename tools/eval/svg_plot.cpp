// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "tools/common/cli/tool_error.hpp"
#include "tools/eval/svg_plot_detail.hpp"

namespace fidpose::tools {

using namespace detail;

namespace {

constexpr double kTickFontPx = 11.0;
constexpr const char* kFont = "font-family=\"Helvetica,Arial,sans-serif\"";

/// What a stacked layout imposes on one panel.
struct Overrides {
  std::optional<Range> x;
  std::optional<double> left;
};

struct Extent {
  double lo = INFINITY;
  double hi = -INFINITY;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return lo > hi; }
};

void checkSizes(const Plot& plot, const char* kind, const std::string& label, size_t a, size_t b,
                const char* what) {
  if (a == b) return;
  throw ToolError("plot \"" + plot.title + "\": " + kind + " \"" + label + "\" has " + std::to_string(a) +
                  " x values but " + std::to_string(b) + " " + what + " values");
}

void validate(const Plot& plot) {
  if (plot.width_px < 160 || plot.height_px < 100) {
    throw ToolError("plot \"" + plot.title + "\": size " + std::to_string(plot.width_px) + "x" +
                    std::to_string(plot.height_px) + " px is under the 160x100 px minimum");
  }
  for (const LineSeries& s : plot.lines) checkSizes(plot, "line", s.label, s.x.size(), s.y.size(), "y");
  for (const ScatterSeries& s : plot.scatters)
    checkSizes(plot, "scatter", s.label, s.x.size(), s.y.size(), "y");
  for (const Band& b : plot.bands) {
    checkSizes(plot, "band", b.label, b.x.size(), b.lo.size(), "lo");
    checkSizes(plot, "band", b.label, b.x.size(), b.hi.size(), "hi");
  }
  for (const Axis* axis : {&plot.x, &plot.y}) {
    const char* name = axis == &plot.x ? "x" : "y";
    if ((axis->min && !std::isfinite(*axis->min)) || (axis->max && !std::isfinite(*axis->max)) ||
        (axis->min && axis->max && !(*axis->min < *axis->max))) {
      throw ToolError("plot \"" + plot.title + "\": the fixed " + name + " range needs finite min < max");
    }
    if (!(axis->padding >= 0.0 && axis->padding < 1.0)) {
      throw ToolError("plot \"" + plot.title + "\": " + name + " axis padding must be in [0, 1)");
    }
  }
}

// Extents of the finite points; a point counts only when all of its coordinates are finite.
void dataExtents(const Plot& plot, Extent& ex, Extent& ey) {
  auto both = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    for (size_t i = 0; i < xs.size(); ++i) {
      if (std::isfinite(xs[i]) && std::isfinite(ys[i])) {
        ex.add(xs[i]);
        ey.add(ys[i]);
      }
    }
  };
  for (const LineSeries& s : plot.lines) both(s.x, s.y);
  for (const ScatterSeries& s : plot.scatters) both(s.x, s.y);
  for (const Band& b : plot.bands) {
    for (size_t i = 0; i < b.x.size(); ++i) {
      if (std::isfinite(b.x[i]) && std::isfinite(b.lo[i]) && std::isfinite(b.hi[i])) {
        ex.add(b.x[i]);
        ey.add(b.lo[i]);
        ey.add(b.hi[i]);
      }
    }
  }
  if (ex.empty()) return;  // reference lines alone are no data
  for (const ReferenceLine& r : plot.references) ey.add(r.y);
}

Range axisRange(const Extent& data, const Axis& axis) {
  double lo = axis.min ? *axis.min : data.lo;
  double hi = axis.max ? *axis.max : data.hi;
  if (axis.include_zero) {
    if (!axis.min) lo = std::min(lo, 0.0);
    if (!axis.max) hi = std::max(hi, 0.0);
  }
  if (!(hi > lo)) {
    if (axis.min) {
      hi = lo + std::max(1.0, std::abs(lo));
    } else if (axis.max) {
      lo = hi - std::max(1.0, std::abs(hi));
    }
  }
  widenDegenerate(lo, hi);
  const double pad = axis.padding * (hi - lo);
  // An end that is zero because zero was asked for stays at zero: the axis starts at the baseline.
  if (!axis.min && !(axis.include_zero && lo == 0.0)) lo -= pad;
  if (!axis.max && !(axis.include_zero && hi == 0.0)) hi += pad;
  return {lo, hi};
}

std::optional<Range> xRangeAlone(const Plot& plot) {
  Extent ex, ey;
  dataExtents(plot, ex, ey);
  if (ex.empty()) return std::nullopt;
  return axisRange(ex, plot.x);
}

double leftMargin(const Plot& plot, const std::vector<std::string>& y_labels) {
  double widest = 0.0;
  for (const std::string& s : y_labels) widest = std::max(widest, textWidth(s));
  return std::max(44.0, 10.0 + (plot.y.label.empty() ? 0.0 : 18.0) + widest + 8.0);
}

Layout makeLayout(const Plot& plot, const Overrides& over, std::vector<LegendEntry>& legend) {
  Layout l;
  Extent ex, ey;
  dataExtents(plot, ex, ey);
  l.has_data = !ex.empty();
  if (l.has_data) {
    l.x = over.x ? *over.x : axisRange(ex, plot.x);
    l.y = axisRange(ey, plot.y);
    l.x_ticks = niceTicks(l.x.lo, l.x.hi);
    l.y_ticks = niceTicks(l.y.lo, l.y.hi);
    l.x_labels = tickLabels(l.x_ticks);
    l.y_labels = tickLabels(l.y_ticks);
  }
  l.left = over.left ? *over.left : leftMargin(plot, l.y_labels);
  double right_margin = 16.0;
  if (!l.x_labels.empty()) right_margin = std::max(right_margin, 0.5 * textWidth(l.x_labels.back()) + 4.0);
  const double right = plot.width_px - right_margin;
  l.width = std::max(20.0, right - l.left);
  l.legend_top = plot.title.empty() ? 8.0 : 28.0;
  legend = legendEntries(plot);
  const int rows = placeLegend(legend, l.left, right);
  l.top = l.legend_top + rows * kLegendRowPx + 6.0;
  const double bottom = 8.0 + 16.0 + (plot.x.label.empty() ? 0.0 : 16.0);
  l.height = std::max(20.0, plot.height_px - l.top - bottom);
  return l;
}

void appendAxes(std::string& out, const Plot& plot, const Layout& l) {
  const double bottom = l.top + l.height;
  std::string d;
  for (double t : l.x_ticks) {
    d += 'M';
    appendNum(d, l.px(t));
    d += ' ';
    appendNum(d, bottom);
    d += "v4";
  }
  for (double t : l.y_ticks) {
    d += 'M';
    appendNum(d, l.left);
    d += ' ';
    appendNum(d, l.py(t));
    d += "h-4";
  }
  if (!d.empty()) out += "<path d=\"" + d + "\" stroke=\"#888\" stroke-width=\"1\" fill=\"none\"/>\n";
  const std::string attr_x = " font-size=\"" + num(kTickFontPx) + "\" fill=\"#444\" text-anchor=\"middle\"";
  // Long labels on a narrow plot: label every second (third, ...) tick rather than overlap them.
  double widest = 0.0;
  for (const std::string& s : l.x_labels) widest = std::max(widest, textWidth(s));
  size_t stride = 1;
  if (l.x_ticks.size() > 1) {
    const double spacing = l.px(l.x_ticks[1]) - l.px(l.x_ticks[0]);
    while (stride < l.x_ticks.size() && widest + 8.0 > spacing * static_cast<double>(stride)) ++stride;
  }
  for (size_t i = 0; i < l.x_ticks.size(); i += stride)
    appendText(out, l.px(l.x_ticks[i]), bottom + 16.0, attr_x.c_str(), l.x_labels[i]);
  const std::string attr_y = " font-size=\"" + num(kTickFontPx) + "\" fill=\"#444\" text-anchor=\"end\"";
  for (size_t i = 0; i < l.y_ticks.size(); ++i)
    appendText(out, l.left - 7.0, l.py(l.y_ticks[i]) + 4.0, attr_y.c_str(), l.y_labels[i]);
  if (!plot.x.label.empty()) {
    appendText(out, l.left + 0.5 * l.width, bottom + 33.0,
               " font-size=\"12\" fill=\"#222\" text-anchor=\"middle\"", plot.x.label);
  }
  if (!plot.y.label.empty()) {
    const double cy = l.top + 0.5 * l.height;
    out += "<text transform=\"translate(14," + num(cy) +
           ") rotate(-90)\" font-size=\"12\" fill=\"#222\" text-anchor=\"middle\">" +
           xmlEscape(plot.y.label) + "</text>\n";
  }
}

void appendPanel(std::string& out, const Plot& plot, const Overrides& over, int index) {
  validate(plot);
  std::vector<LegendEntry> legend;
  const Layout l = makeLayout(plot, over, legend);
  if (!plot.title.empty())
    appendText(out, l.left, 19.0, " font-size=\"14\" font-weight=\"bold\" fill=\"#222\"", plot.title);
  const std::string frame = "x=\"" + num(l.left) + "\" y=\"" + num(l.top) + "\" width=\"" + num(l.width) +
                            "\" height=\"" + num(l.height) + "\"";
  if (!l.has_data) {
    out += "<rect class=\"plot-area\" " + frame + " fill=\"none\" stroke=\"#888\" stroke-width=\"1\"/>\n";
    appendText(out, l.left + 0.5 * l.width, l.top + 0.5 * l.height + 5.0,
               " font-size=\"14\" fill=\"#888\" text-anchor=\"middle\"", "no data");
    appendAxes(out, plot, l);
    return;
  }
  appendLegend(out, legend, l);
  appendGrid(out, l);
  const std::string clip = "fidpose-clip-" + std::to_string(index);
  out += "<clipPath id=\"" + clip + "\"><rect " + frame + "/></clipPath>\n";
  out += "<g clip-path=\"url(#" + clip + ")\">\n";
  for (size_t i = 0; i < plot.bands.size(); ++i)
    appendBand(out, plot.bands[i], colourOf(plot.bands[i].colour, static_cast<int>(i)), l);
  for (const ReferenceLine& r : plot.references) appendReference(out, r, l);
  const int n_lines = static_cast<int>(plot.lines.size());
  for (int i = 0; i < n_lines; ++i) {
    const LineSeries& s = plot.lines[static_cast<size_t>(i)];
    appendLine(out, s, colourOf(s.colour, i), l);
  }
  for (size_t i = 0; i < plot.scatters.size(); ++i) {
    const ScatterSeries& s = plot.scatters[i];
    appendScatter(out, s, colourOf(s.colour, n_lines + static_cast<int>(i)), l);
  }
  out += "</g>\n";
  out += "<rect class=\"plot-area\" " + frame + " fill=\"none\" stroke=\"#888\" stroke-width=\"1\"/>\n";
  for (const ReferenceLine& r : plot.references) {
    if (r.label.empty() || !(r.y >= l.y.lo && r.y <= l.y.hi)) continue;
    appendText(out, l.left + l.width - 4.0, l.py(r.y) - 4.0,
               " font-size=\"10\" fill=\"#555\" text-anchor=\"end\" stroke=\"white\" stroke-width=\"3\" "
               "stroke-opacity=\"0.8\" paint-order=\"stroke\"",
               r.label);
  }
  appendAxes(out, plot, l);
}

std::string documentStart(int width, int height) {
  const std::string w = std::to_string(width), h = std::to_string(height);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\" " + kFont + ">\n<rect width=\"" +
         w + "\" height=\"" + h + "\" fill=\"white\"/>\n";
}

}  // namespace

Plot::Plot(std::string title_text, std::string x_label, std::string y_label) : title(std::move(title_text)) {
  x.label = std::move(x_label);
  y.label = std::move(y_label);
}

LineSeries& Plot::addLine(std::vector<double> xs, std::vector<double> ys, std::string label,
                          std::string colour, bool dashed) {
  lines.push_back(LineSeries{std::move(xs), std::move(ys), std::move(label), std::move(colour), dashed});
  return lines.back();
}

Band& Plot::addBand(std::vector<double> xs, std::vector<double> lo, std::vector<double> hi, std::string label,
                    std::string colour) {
  bands.push_back(Band{std::move(xs), std::move(lo), std::move(hi), std::move(label), std::move(colour)});
  return bands.back();
}

ScatterSeries& Plot::addScatter(std::vector<double> xs, std::vector<double> ys, std::string label,
                                std::string colour, double radius_px) {
  scatters.push_back(
      ScatterSeries{std::move(xs), std::move(ys), std::move(label), std::move(colour), radius_px});
  return scatters.back();
}

ReferenceLine& Plot::addReference(double y_value, std::string label) {
  references.push_back(ReferenceLine{y_value, std::move(label)});
  return references.back();
}

std::string Plot::svg() const {
  validate(*this);
  std::string out = documentStart(width_px, height_px);
  appendPanel(out, *this, Overrides{}, 0);
  out += "</svg>\n";
  return out;
}

std::string stackPlots(const std::vector<Plot>& panels, bool share_x) {
  if (panels.empty()) throw ToolError("stackPlots: no panel to draw");
  int width = 0, height = 0;
  for (const Plot& p : panels) {
    validate(p);
    width = std::max(width, p.width_px);
    height += p.height_px;
  }
  Overrides shared;
  if (share_x) {
    Extent ex;
    for (const Plot& p : panels) {
      if (const std::optional<Range> r = xRangeAlone(p)) {
        ex.add(r->lo);
        ex.add(r->hi);
      }
    }
    if (!ex.empty()) shared.x = Range{ex.lo, ex.hi};
    double left = 0.0;
    for (const Plot& p : panels) {
      std::vector<LegendEntry> legend;
      left = std::max(left, makeLayout(p, shared, legend).left);
    }
    shared.left = left;
  }
  std::string out = documentStart(width, height);
  int offset = 0;
  for (size_t i = 0; i < panels.size(); ++i) {
    out += "<g transform=\"translate(0," + std::to_string(offset) + ")\">\n";
    appendPanel(out, panels[i], shared, static_cast<int>(i));
    out += "</g>\n";
    offset += panels[i].height_px;
  }
  out += "</svg>\n";
  return out;
}

}  // namespace fidpose::tools
