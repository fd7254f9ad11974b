#include "tools/eval/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "tools/common/tool_error.hpp"

namespace fidpose::tools {

namespace {

// Okabe & Ito's colour-blind-safe palette (yellow last: it is faint on white).
constexpr const char* kPalette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                    "#e69f00", "#56b4e9", "#000000", "#f0e442"};
constexpr int kPaletteSize = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);
constexpr double kMaxPixel = 1e6;  // coordinates of far-off points are clamped (the clip path hides them)
constexpr double kTickFontPx = 11.0;
constexpr double kCharWidthPx = 6.2;  // mean advance of an 11 px sans-serif character, for layout
constexpr double kLegendRowPx = 16.0;
constexpr const char* kFont = "font-family=\"Helvetica,Arial,sans-serif\"";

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

// Pixel values with at most two decimals and no trailing zeros; integer arithmetic keeps long polylines fast.
void appendNum(std::string& out, double v) {
  long long n = std::llround(v * 100.0);
  if (n < 0) {
    out += '-';
    n = -n;
  }
  char buf[32];
  int len = std::snprintf(buf, sizeof buf, "%lld", n / 100);
  out.append(buf, static_cast<size_t>(len));
  const long long frac = n % 100;
  if (frac != 0) {
    out += '.';
    out += static_cast<char>('0' + frac / 10);
    if (frac % 10 != 0) out += static_cast<char>('0' + frac % 10);
  }
}

std::string num(double v) {
  std::string s;
  appendNum(s, v);
  return s;
}

size_t displayLength(std::string_view text) {
  return static_cast<size_t>(std::count_if(
      text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

double textWidth(std::string_view text) { return static_cast<double>(displayLength(text)) * kCharWidthPx; }

std::string colourOf(const std::string& given, int palette_index) {
  if (!given.empty()) return xmlEscape(given);
  return kPalette[((palette_index % kPaletteSize) + kPaletteSize) % kPaletteSize];
}

// A range of zero (or numerically negligible) width becomes v ± 10% of |v|, or ±1 around zero.
void widenDegenerate(double& lo, double& hi) {
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo > 1e-9 * scale && hi > lo) return;
  const double centre = 0.5 * (lo + hi);
  const double half = centre == 0.0 ? 1.0 : 0.1 * std::abs(centre);
  lo = centre - half;
  hi = centre + half;
}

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

struct LegendEntry {
  enum class Kind { kLine, kScatter, kBand } kind;
  std::string label;
  std::string colour;
  bool dashed = false;
  double size = 0.0;  // line width or marker radius
  double x = 0.0, row = 0.0;
};

std::vector<LegendEntry> legendEntries(const Plot& plot) {
  std::vector<LegendEntry> entries;
  const int n_lines = static_cast<int>(plot.lines.size());
  for (int i = 0; i < n_lines; ++i) {
    const LineSeries& s = plot.lines[static_cast<size_t>(i)];
    if (!s.label.empty())
      entries.push_back({LegendEntry::Kind::kLine, s.label, colourOf(s.colour, i), s.dashed, s.width_px});
  }
  for (size_t i = 0; i < plot.scatters.size(); ++i) {
    const ScatterSeries& s = plot.scatters[i];
    if (!s.label.empty()) {
      entries.push_back({LegendEntry::Kind::kScatter, s.label,
                         colourOf(s.colour, n_lines + static_cast<int>(i)), false, s.radius_px});
    }
  }
  for (size_t i = 0; i < plot.bands.size(); ++i) {
    const Band& b = plot.bands[i];
    if (!b.label.empty())
      entries.push_back(
          {LegendEntry::Kind::kBand, b.label, colourOf(b.colour, static_cast<int>(i)), false, 0.0});
  }
  return entries;
}

// Places legend entries in rows from `left` to `right`; returns the number of rows.
int placeLegend(std::vector<LegendEntry>& entries, double left, double right) {
  if (entries.empty()) return 0;
  int row = 0;
  double x = left;
  for (LegendEntry& e : entries) {
    const double w = 22.0 + textWidth(e.label);
    if (x > left && x + w > right) {
      ++row;
      x = left;
    }
    e.x = x;
    e.row = row;
    x += w + 16.0;
  }
  return row + 1;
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

void appendText(std::string& out, double x, double y, const char* attributes, std::string_view text) {
  out += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\"" + attributes + ">" + xmlEscape(text) + "</text>\n";
}

void appendLegend(std::string& out, const std::vector<LegendEntry>& legend, const Layout& l) {
  for (const LegendEntry& e : legend) {
    const double mid = l.legend_top + e.row * kLegendRowPx + 8.0;
    if (e.kind == LegendEntry::Kind::kLine) {
      out += "<line x1=\"" + num(e.x) + "\" y1=\"" + num(mid) + "\" x2=\"" + num(e.x + 18.0) + "\" y2=\"" +
             num(mid) + "\" stroke=\"" + e.colour + "\" stroke-width=\"" + num(std::max(e.size, 2.0)) + "\"" +
             (e.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>\n";
    } else if (e.kind == LegendEntry::Kind::kScatter) {
      out += "<circle cx=\"" + num(e.x + 9.0) + "\" cy=\"" + num(mid) + "\" r=\"" +
             num(std::clamp(e.size, 2.0, 6.0)) + "\" fill=\"" + e.colour + "\"/>\n";
    } else {
      out += "<rect x=\"" + num(e.x) + "\" y=\"" + num(mid - 5.0) + "\" width=\"18\" height=\"10\" fill=\"" +
             e.colour + "\" fill-opacity=\"0.3\"/>\n";
    }
    appendText(out, e.x + 22.0, mid + 4.0, " font-size=\"11\" fill=\"#333\"", e.label);
  }
}

void appendGrid(std::string& out, const Layout& l) {
  std::string d;
  for (double t : l.x_ticks) {
    d += 'M';
    appendNum(d, l.px(t));
    d += ' ';
    appendNum(d, l.top);
    d += 'V';
    appendNum(d, l.top + l.height);
  }
  for (double t : l.y_ticks) {
    d += 'M';
    appendNum(d, l.left);
    d += ' ';
    appendNum(d, l.py(t));
    d += 'H';
    appendNum(d, l.left + l.width);
  }
  if (!d.empty()) out += "<path d=\"" + d + "\" stroke=\"#e4e4e4\" stroke-width=\"1\" fill=\"none\"/>\n";
  if (l.y.lo < 0.0 && l.y.hi > 0.0) {  // the zero line a shade darker than the grid
    out += "<path d=\"M" + num(l.left) + " " + num(l.py(0.0)) + "H" + num(l.left + l.width) +
           "\" stroke=\"#b8b8b8\" stroke-width=\"1\" fill=\"none\"/>\n";
  }
}

// Calls emit(begin, end) for each maximal run of indices whose coordinates are all finite.
template <typename Finite, typename Emit>
void forEachRun(size_t n, Finite finite, Emit emit) {
  size_t i = 0;
  while (i < n) {
    while (i < n && !finite(i)) ++i;
    size_t j = i;
    while (j < n && finite(j)) ++j;
    if (j > i) emit(i, j);
    i = j;
  }
}

void appendBand(std::string& out, const Band& b, const std::string& colour, const Layout& l) {
  auto finite = [&](size_t i) {
    return std::isfinite(b.x[i]) && std::isfinite(b.lo[i]) && std::isfinite(b.hi[i]);
  };
  std::string body;
  forEachRun(b.x.size(), finite, [&](size_t begin, size_t end) {
    if (end - begin < 2) return;
    body += "<polygon points=\"";
    for (size_t i = begin; i < end; ++i) {
      appendNum(body, l.px(b.x[i]));
      body += ',';
      appendNum(body, l.py(b.hi[i]));
      body += ' ';
    }
    for (size_t i = end; i-- > begin;) {
      appendNum(body, l.px(b.x[i]));
      body += ',';
      appendNum(body, l.py(b.lo[i]));
      if (i > begin) body += ' ';
    }
    body += "\"/>\n";
  });
  if (body.empty()) return;
  out += "<g fill=\"" + colour + "\" fill-opacity=\"" + num(std::clamp(b.opacity, 0.0, 1.0)) +
         "\" stroke=\"none\">\n" + body + "</g>\n";
}

void appendLine(std::string& out, const LineSeries& s, const std::string& colour, const Layout& l) {
  auto finite = [&](size_t i) { return std::isfinite(s.x[i]) && std::isfinite(s.y[i]); };
  std::string body;
  body.reserve(s.x.size() * 14);
  std::string point;
  forEachRun(s.x.size(), finite, [&](size_t begin, size_t end) {
    if (end - begin == 1) {
      body += "<circle cx=\"" + num(l.px(s.x[begin])) + "\" cy=\"" + num(l.py(s.y[begin])) + "\" r=\"" +
              num(std::max(s.width_px, 1.0)) + "\" fill=\"" + colour + "\" stroke=\"none\"/>\n";
      return;
    }
    body += "<polyline points=\"";
    std::string last;
    for (size_t i = begin; i < end; ++i) {
      point.clear();
      appendNum(point, l.px(s.x[i]));
      point += ',';
      appendNum(point, l.py(s.y[i]));
      if (point == last) continue;  // same pixel as the previous point: nothing to draw
      if (!last.empty()) body += ' ';
      body += point;
      last.swap(point);
    }
    body += "\"/>\n";
  });
  if (body.empty()) return;
  out += "<g fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"" + num(std::max(s.width_px, 0.1)) +
         "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"" +
         (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + ">\n" + body + "</g>\n";
}

void appendScatter(std::string& out, const ScatterSeries& s, const std::string& colour, const Layout& l) {
  std::string body;
  const std::string r = num(std::max(s.radius_px, 0.5));
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    body += "<circle cx=\"" + num(l.px(s.x[i])) + "\" cy=\"" + num(l.py(s.y[i])) + "\" r=\"" + r + "\"/>\n";
  }
  if (!body.empty()) out += "<g fill=\"" + colour + "\" stroke=\"none\">\n" + body + "</g>\n";
}

void appendReference(std::string& out, const ReferenceLine& r, const Layout& l) {
  const std::string colour = colourOf(r.colour.empty() ? std::string("#555555") : r.colour, 0);
  out += "<path d=\"M" + num(l.left) + " " + num(l.py(r.y)) + "H" + num(l.left + l.width) + "\" stroke=\"" +
         colour + "\" stroke-width=\"1\" fill=\"none\"" + (r.dashed ? " stroke-dasharray=\"4 3\"" : "") +
         "/>\n";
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

std::vector<double> niceTicks(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  widenDegenerate(lo, hi);
  const double span = hi - lo;
  if (!std::isfinite(span)) return {};
  const int k0 = static_cast<int>(std::floor(std::log10(span)));
  constexpr int kMultipliers[] = {1, 2, 5};
  // Steps from fine to coarse; the count nearest 6 within [4, 8] wins, ties going to the coarser step. A
  // range that no step fits (e.g. 6..22: 9 twos or 3 fives) takes the count nearest to [4, 8], ties going
  // to the finer step: 9 ticks say more than 3.
  int best_k = k0, best_m = 1;
  long long best_first = 0, best_last = -1;
  double best_score = INFINITY;
  for (int k = k0 - 2; k <= k0 + 1; ++k) {
    for (int m : kMultipliers) {
      const double step = m * std::pow(10.0, k);
      const auto first = static_cast<long long>(std::ceil(lo / step - 1e-9));
      const auto last = static_cast<long long>(std::floor(hi / step + 1e-9));
      const auto count = static_cast<double>(last - first + 1);
      const bool fits = count >= 4 && count <= 8;
      const double score = fits ? std::abs(count - 6.0) : 100.0 + std::max(4.0 - count, count - 8.0);
      if (score < best_score || (fits && score == best_score)) {
        best_score = score;
        best_k = k;
        best_m = m;
        best_first = first;
        best_last = last;
      }
    }
  }
  // i * m / 10^-k rather than i * (m * 10^k): the division by an exact power of ten rounds correctly,
  // so 0.6 comes out as 0.6 and not 0.6000000000000001.
  std::vector<double> ticks;
  const double power = std::pow(10.0, std::abs(best_k));
  for (long long i = best_first; i <= best_last; ++i) {
    const double units = static_cast<double>(i) * best_m;
    const double t = best_k < 0 ? units / power : units * power;
    ticks.push_back(t == 0.0 ? 0.0 : t);  // no negative zero
  }
  return ticks;
}

std::vector<std::string> tickLabels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  if (ticks.empty()) return labels;
  double largest = 0.0;
  for (double t : ticks) largest = std::max(largest, std::abs(t));
  double step = ticks.size() > 1 ? std::abs(ticks[1] - ticks[0]) : largest;
  if (!(step > 0.0)) step = 1.0;
  // Decimals that write the step exactly (0.2 -> 1, 0.25 -> 2, 5e-7 -> 7): each label then has enough.
  int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-6)));
  while (decimals < 17) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) <= 1e-6 * scaled) break;
    ++decimals;
  }
  const bool exponent = largest >= 1e6 || (largest > 0.0 && largest < 1e-3);
  char buf[64];
  for (double t : ticks) {
    std::string s;
    if (t == 0.0) {
      s = "0";
    } else if (exponent) {
      const int value_exp = static_cast<int>(std::floor(std::log10(std::abs(t)) + 1e-9));
      const int digits = std::clamp(value_exp + decimals + 1, 1, 17);
      std::snprintf(buf, sizeof buf, "%.*e", digits - 1, t);
      std::string text = buf;
      const size_t e = text.find('e');
      std::string mantissa = text.substr(0, e);
      if (mantissa.find('.') != std::string::npos) {
        while (mantissa.back() == '0') mantissa.pop_back();
        if (mantissa.back() == '.') mantissa.pop_back();
      }
      const int exp_value = std::atoi(text.c_str() + e + 1);
      s = mantissa + "e" + std::to_string(exp_value);
    } else {
      std::snprintf(buf, sizeof buf, "%.*f", decimals, t);
      s = buf;
      if (s.find('.') != std::string::npos) {
        while (s.back() == '0') s.pop_back();
        if (s.back() == '.') s.pop_back();
      }
      if (s == "-0") s = "0";
    }
    labels.push_back(s);
  }
  return labels;
}

std::string xmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += '?';
        } else {
          out += c;
        }
    }
  }
  return out;
}

}  // namespace fidpose::tools
