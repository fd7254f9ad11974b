// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/svg_plot.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tools/common/cli/tool_error.hpp"
#include "unit/tools/xml_check.hpp"

namespace fidpose::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The numeric value of attribute `name` in the first tag at or after `from` that starts with `tag`.
double attribute(const std::string& svg, const std::string& tag, const std::string& name, size_t from = 0) {
  const size_t start = svg.find(tag, from);
  REQUIRE(start != std::string::npos);
  const size_t end = svg.find('>', start);
  const size_t at = svg.find(" " + name + "=\"", start);
  REQUIRE(at < end);
  return std::strtod(svg.c_str() + at + name.size() + 3, nullptr);
}

struct Area {
  double x, y, w, h;
};

Area plotArea(const std::string& svg, size_t from = 0) {
  const std::string tag = "<rect class=\"plot-area\"";
  return {attribute(svg, tag, "x", from), attribute(svg, tag, "y", from), attribute(svg, tag, "width", from),
          attribute(svg, tag, "height", from)};
}

/// The points of every polyline, in document order.
std::vector<std::vector<std::pair<double, double>>> polylines(const std::string& svg) {
  std::vector<std::vector<std::pair<double, double>>> all;
  const std::string key = "<polyline points=\"";
  for (size_t i = svg.find(key); i != std::string::npos; i = svg.find(key, i + 1)) {
    const char* p = svg.c_str() + i + key.size();
    std::vector<std::pair<double, double>> points;
    while (*p != '"') {
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      REQUIRE(*end == ',');
      const double y = std::strtod(end + 1, &end);
      points.emplace_back(x, y);
      p = end;
      if (*p == ' ') ++p;
    }
    all.push_back(points);
  }
  return all;
}

Plot fullPlot() {
  Plot p("x error <mm> & \"bias\"", "frame", "error [mm]");
  std::vector<double> x, y, lo, hi;
  for (int i = 0; i < 50; ++i) {
    x.push_back(i);
    y.push_back(std::sin(0.2 * i));
    lo.push_back(y.back() - 0.3);
    hi.push_back(y.back() + 0.3);
  }
  p.addBand(x, lo, hi, "±2σ");
  p.addLine(x, y, "x error");
  p.addLine(x, hi, "limit's edge", "#123456", true);
  p.addScatter({3.0, 7.0}, {0.5, -0.5}, "outliers");
  p.addReference(0.8, "limit 0.8 mm");
  return p;
}

}  // namespace

TEST_CASE("ticks of the unit range are tenths in steps of two", "[svg_plot]") {
  const std::vector<double> t = niceTicks(0.0, 1.0);
  const std::vector<double> expected{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  REQUIRE(t.size() == expected.size());
  for (size_t i = 0; i < t.size(); ++i) CHECK(t[i] == Approx(expected[i]).margin(1e-15));
  CHECK(tickLabels(t) == std::vector<std::string>{"0", "0.2", "0.4", "0.6", "0.8", "1"});
  CHECK(niceTicks(1.0, 0.0) == t);
}

TEST_CASE("ticks of an off-grid range fall on multiples of two inside it", "[svg_plot]") {
  const std::vector<double> t = niceTicks(-3.7, 12.1);
  CHECK(t == std::vector<double>{-2, 0, 2, 4, 6, 8, 10, 12});
  CHECK(tickLabels(t) == std::vector<std::string>{"-2", "0", "2", "4", "6", "8", "10", "12"});
}

TEST_CASE("ticks of micro ranges are labelled in exponent form", "[svg_plot]") {
  const std::vector<double> t = niceTicks(1e-6, 3e-6);
  const std::vector<double> expected{1e-6, 1.5e-6, 2e-6, 2.5e-6, 3e-6};
  REQUIRE(t.size() == expected.size());
  for (size_t i = 0; i < t.size(); ++i) CHECK(t[i] == Approx(expected[i]).margin(1e-20));
  CHECK(tickLabels(t) == std::vector<std::string>{"1e-6", "1.5e-6", "2e-6", "2.5e-6", "3e-6"});
  CHECK(tickLabels(niceTicks(0.0, 1e-6)) ==
        std::vector<std::string>{"0", "2e-7", "4e-7", "6e-7", "8e-7", "1e-6"});
}

TEST_CASE("tick labels use fixed form in the middle magnitudes and exponents for large ones", "[svg_plot]") {
  CHECK(tickLabels({0.001, 0.0015, 0.002}) == std::vector<std::string>{"0.001", "0.0015", "0.002"});
  CHECK(tickLabels({-1000, 0, 1000}) == std::vector<std::string>{"-1000", "0", "1000"});
  CHECK(tickLabels({0, 5e6, 1e7, 1.5e7}) == std::vector<std::string>{"0", "5e6", "1e7", "1.5e7"});
  CHECK(tickLabels({-0.5, -0.25, 0.0}) == std::vector<std::string>{"-0.5", "-0.25", "0"});
  CHECK(tickLabels({}).empty());
}

TEST_CASE("a zero-width range is widened around its value", "[svg_plot]") {
  for (double v : {5.0, 0.0, -2e-6, 1e9}) {
    const std::vector<double> t = niceTicks(v, v);
    INFO("value " << v);
    REQUIRE(t.size() >= 4);
    CHECK(t.size() <= 8);
    const double half = v == 0.0 ? 1.0 : 0.1 * std::abs(v);
    bool has_value = false;
    for (double tick : t) {
      CHECK(std::abs(tick - v) <= half * (1 + 1e-12));
      has_value |= std::abs(tick - v) <= 1e-12 * std::max(1.0, std::abs(v));
    }
    CHECK(has_value);
  }
  CHECK(niceTicks(kNaN, 1.0).empty());
  CHECK(niceTicks(0.0, kInf).empty());
}

TEST_CASE("ticks are mostly 4 to 8 even steps of 1 2 or 5 times a power of ten", "[svg_plot]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> exponent(-9.0, 9.0), unit(-1.0, 1.0);
  int misfits = 0;  // ranges no step of 1, 2 or 5 fits with 4 to 8 ticks
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    const double a = unit(rng) * scale, b = a + std::abs(unit(rng)) * scale + 1e-3 * scale;
    const std::vector<double> t = niceTicks(a, b);
    INFO("range " << a << " .. " << b);
    REQUIRE(t.size() >= 3);
    CHECK(t.size() <= 9);
    if (t.size() < 4 || t.size() > 8) ++misfits;
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    CHECK((std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6));
    for (size_t i = 0; i < t.size(); ++i) {
      CHECK(t[i] >= a - 1e-9 * step);
      CHECK(t[i] <= b + 1e-9 * step);
      if (i > 0) CHECK(t[i] - t[i - 1] == Approx(step).epsilon(1e-9));
    }
    // Labels of distinct ticks are distinct (enough decimals for the step).
    const std::vector<std::string> labels = tickLabels(t);
    for (size_t i = 1; i < labels.size(); ++i) CHECK(labels[i] != labels[i - 1]);
  }
  CHECK(misfits < 100);
  CHECK(niceTicks(6.0, 22.0).size() == 9);
}

TEST_CASE("a data point lands on the pixel the axis ranges give", "[svg_plot]") {
  Plot p("mapping", "x", "y");
  p.x.min = 0.0;
  p.x.max = 10.0;
  p.y.min = -5.0;
  p.y.max = 5.0;
  p.addScatter({2.5, 10.0}, {2.5, -5.0});
  const std::string svg = p.svg();
  const Area a = plotArea(svg);
  CHECK(a.w > 500);
  CHECK(a.h > 150);
  const size_t first = svg.find("<circle cx=");
  CHECK(attribute(svg, "<circle", "cx", first) == Approx(a.x + 0.25 * a.w).margin(0.011));
  CHECK(attribute(svg, "<circle", "cy", first) == Approx(a.y + 0.25 * a.h).margin(0.011));
  const size_t second = svg.find("<circle cx=", first + 1);
  CHECK(attribute(svg, "<circle", "cx", second) == Approx(a.x + a.w).margin(0.011));
  CHECK(attribute(svg, "<circle", "cy", second) == Approx(a.y + a.h).margin(0.011));
}

TEST_CASE("automatic ranges pad the data and reach zero when asked", "[svg_plot]") {
  Plot p;
  p.x.padding = 0.0;
  p.y.include_zero = true;
  p.addLine({0.0, 10.0}, {5.0, 10.0});
  const std::string svg = p.svg();
  const Area a = plotArea(svg);
  const auto lines = polylines(svg);
  REQUIRE(lines.size() == 1);
  REQUIRE(lines[0].size() == 2);
  // x without padding: the ends of the line are the edges of the area.
  CHECK(lines[0][0].first == Approx(a.x).margin(0.011));
  CHECK(lines[0][1].first == Approx(a.x + a.w).margin(0.011));
  // y from exactly zero (no padding below the baseline) to 10 + 4% of 10.
  CHECK(lines[0][0].second == Approx(a.y + a.h * (1 - 5.0 / 10.4)).margin(0.011));
  CHECK(lines[0][1].second == Approx(a.y + a.h * (1 - 10.0 / 10.4)).margin(0.011));
}

TEST_CASE("x tick labels are thinned out rather than overlapped on a narrow plot", "[svg_plot]") {
  const std::string x_label_attrs = "font-size=\"11\" fill=\"#444\" text-anchor=\"middle\"";
  Plot p;
  p.x.min = 0.0;
  p.x.max = 100000.0;
  p.addLine({0.0, 100000.0}, {0.0, 1.0});
  REQUIRE(niceTicks(0.0, 100000.0).size() == 6);
  CHECK(countOf(p.svg(), x_label_attrs) == 6);
  p.width_px = 200;
  const size_t narrow = countOf(p.svg(), x_label_attrs);
  CHECK(narrow >= 2);
  CHECK(narrow <= 3);
}

TEST_CASE("a NaN point breaks a line into two polylines", "[svg_plot]") {
  Plot p("gaps", "frame", "error");
  std::vector<double> x, y;
  for (int i = 0; i < 10; ++i) {
    x.push_back(i);
    y.push_back(i == 4 ? kNaN : 0.1 * i * i);
  }
  p.addLine(x, y);
  const std::string svg = p.svg();
  const auto lines = polylines(svg);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0].size() == 4);
  CHECK(lines[1].size() == 5);
  CHECK(lines[0].back().first < lines[1].front().first);
  CHECK(svg.find("nan") == std::string::npos);

  SECTION("an infinite x breaks it too and a lone point becomes a dot") {
    Plot q;
    q.addLine({0, 1, kInf, 3, kNaN, 5, 6}, {0, 1, 2, 3, 4, 5, 6});
    const std::string s = q.svg();
    CHECK(polylines(s).size() == 2);
    CHECK(countOf(s, "<circle") == 1);
    CHECK(s.find("inf") == std::string::npos);
  }
  SECTION("a band breaks into one polygon per finite run") {
    Plot q;
    q.addBand({0, 1, 2, 3, 4, 5}, {0, 0, 0, kNaN, 0, 0}, {1, 1, 1, 1, 1, 1});
    CHECK(countOf(q.svg(), "<polygon") == 2);
  }
}

TEST_CASE("text is XML-escaped", "[svg_plot]") {
  CHECK(xmlEscape("a&b<c>\"d'e") == "a&amp;b&lt;c&gt;&quot;d&apos;e");
  CHECK(xmlEscape("tab\tok\x01") == "tab\tok?");
  CHECK(xmlEscape("±2σ") == "±2σ");
  const std::string svg = fullPlot().svg();
  CHECK(svg.find("x error &lt;mm&gt; &amp; &quot;bias&quot;") != std::string::npos);
  CHECK(svg.find("limit&apos;s edge") != std::string::npos);
  CHECK(svg.find("<mm>") == std::string::npos);
}

TEST_CASE("an empty or all-NaN plot is a valid document saying no data", "[svg_plot]") {
  Plot empty;
  Plot all_nan("nothing", "x", "y");
  all_nan.addLine({kNaN, 1.0}, {2.0, kNaN});
  all_nan.addReference(1.0, "a limit alone is no data");
  for (const Plot* p : {&empty, &all_nan}) {
    const std::string svg = p->svg();
    CHECK(wellFormedProblem(svg).empty());
    CHECK(svg.find(">no data</text>") != std::string::npos);
    CHECK(svg.find("xmlns=\"http://www.w3.org/2000/svg\"") != std::string::npos);
    CHECK(svg.find("viewBox=\"0 0 720 300\"") != std::string::npos);
    CHECK(countOf(svg, "<polyline") == 0);
  }
  CHECK(fullPlot().svg().find("no data") == std::string::npos);
}

TEST_CASE("the same plot gives the same bytes", "[svg_plot]") {
  const std::string a = fullPlot().svg();
  const std::string b = fullPlot().svg();
  CHECK(a == b);
  const std::vector<Plot> panels{fullPlot(), fullPlot()};
  CHECK(stackPlots(panels) == stackPlots(panels));
}

TEST_CASE("every layer kind gives a well-formed document with legend and reference label", "[svg_plot]") {
  const std::string svg = fullPlot().svg();
  INFO(svg);
  CHECK(wellFormedProblem(svg) == "");
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(countOf(svg, "<polygon") == 1);
  CHECK(countOf(svg, "<polyline") == 2);
  CHECK(countOf(svg, "stroke-dasharray=\"6 4\"") == 1);  // the dashed series
  CHECK(countOf(svg, ">x error</text>") == 1);           // legend entries
  CHECK(countOf(svg, ">outliers</text>") == 1);
  CHECK(countOf(svg, ">±2σ</text>") == 1);
  CHECK(countOf(svg, ">limit 0.8 mm</text>") == 1);  // reference label
  CHECK(svg.find("stroke=\"#123456\"") != std::string::npos);
  CHECK(svg.find("error [mm]") != std::string::npos);
  // The broken-checker check: the checker itself rejects what it should.
  CHECK(wellFormedProblem("<svg><g></svg>") != "");
  CHECK(wellFormedProblem("<svg><text>a & b</text></svg>") != "");
  CHECK(wellFormedProblem("<svg x=\"1></svg>") != "");
}

TEST_CASE("a polyline of ten thousand points is one compact element", "[svg_plot]") {
  std::vector<double> x, y;
  for (int i = 0; i < 10000; ++i) {
    x.push_back(i * 0.001);
    y.push_back(std::sin(i * 0.01) * 1e-3 + std::cos(i * 0.37) * 1e-4);
  }
  Plot p("long", "t [s]", "e [m]");
  p.addLine(x, y, "error");
  const std::string svg = p.svg();
  const auto lines = polylines(svg);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].size() > 1000);  // points on the same pixel are merged, the shape is kept
  CHECK(lines[0].size() <= 10000);
  CHECK(svg.size() < 16 * 10000);
  CHECK(wellFormedProblem(svg).empty());
}

TEST_CASE("stacked panels share the x range and the left margin", "[svg_plot]") {
  std::vector<Plot> panels(3);
  panels[0].addLine({0.0, 10.0}, {0.0, 1.0});
  panels[1].addLine({0.0, 20.0}, {0.0, 123456.0});  // wider y labels: a larger left margin alone
  panels[2].title = "empty panel";
  for (Plot& p : panels) p.x.padding = 0.0;
  const std::string svg = stackPlots(panels);
  CHECK(wellFormedProblem(svg).empty());
  CHECK(svg.find("viewBox=\"0 0 720 900\"") != std::string::npos);
  CHECK(svg.find("translate(0,600)") != std::string::npos);
  CHECK(countOf(svg, "id=\"fidpose-clip-0\"") == 1);
  CHECK(countOf(svg, "id=\"fidpose-clip-1\"") == 1);
  const size_t second = svg.find("<rect class=\"plot-area\"", svg.find("translate(0,300)"));
  const Area a0 = plotArea(svg), a1 = plotArea(svg, second);
  CHECK(a0.x == a1.x);
  CHECK(a0.w == a1.w);
  const auto lines = polylines(svg);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0][1].first == Approx(a0.x + 0.5 * a0.w).margin(0.011));  // x = 10 of 0..20
  CHECK(lines[1][1].first == Approx(a1.x + a1.w).margin(0.011));
  CHECK(svg.find("no data") != std::string::npos);
  CHECK_THROWS_AS(stackPlots({}), ToolError);
}

TEST_CASE("inconsistent input is refused with ToolError", "[svg_plot]") {
  Plot p;
  p.addLine({1, 2, 3}, {1, 2});
  CHECK_THROWS_AS(p.svg(), ToolError);
  Plot band;
  band.addBand({1, 2}, {0, 0}, {1});
  CHECK_THROWS_AS(band.svg(), ToolError);
  Plot fixed;
  fixed.addLine({1, 2}, {1, 2});
  fixed.y.min = 2.0;
  fixed.y.max = 2.0;
  CHECK_THROWS_AS(fixed.svg(), ToolError);
  Plot tiny;
  tiny.width_px = 50;
  CHECK_THROWS_AS(tiny.svg(), ToolError);
}

}  // namespace fidpose::tools
