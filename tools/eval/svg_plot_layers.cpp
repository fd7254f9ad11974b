// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/svg_plot_detail.hpp"

#include <cmath>
#include <cstdio>

// The drawing of svg_plot.hpp's layers and legend into a laid-out panel.

namespace fidpose::tools::detail {

namespace {

// Okabe & Ito's colour-blind-safe palette (yellow last: it is faint on white).
constexpr const char* kPalette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                    "#e69f00", "#56b4e9", "#000000", "#f0e442"};
constexpr int kPaletteSize = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);

std::size_t displayLength(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(
      text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

}  // namespace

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

double textWidth(std::string_view text) { return static_cast<double>(displayLength(text)) * kCharWidthPx; }

std::string colourOf(const std::string& given, int palette_index) {
  if (!given.empty()) return xmlEscape(given);
  return kPalette[((palette_index % kPaletteSize) + kPaletteSize) % kPaletteSize];
}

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

namespace {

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

}  // namespace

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

}  // namespace fidpose::tools::detail
