// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/report_tables.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("significant-digit formatting keeps the asked precision", "[report_tables]") {
  CHECK(formatSignificant(0.012345, 3) == "0.0123");
  CHECK(formatSignificant(1.5, 3) == "1.50");
  CHECK(formatSignificant(1234.56, 3) == "1235");
  CHECK(formatSignificant(123456.0, 2) == "123456");
  CHECK(formatSignificant(9.996, 3) == "10.0");
  CHECK(formatSignificant(0.0001, 2) == "0.00010");
  CHECK(formatSignificant(1.2345e-5, 3) == "1.23e-5");
  CHECK(formatSignificant(-1.234e-5, 2) == "-1.2e-5");
  CHECK(formatSignificant(4e16, 3) == "4.00e16");
  CHECK(formatSignificant(0.0, 3) == "0.00");
  CHECK(formatSignificant(-0.0, 2) == "0.0");
  CHECK(formatSignificant(-42.0, 1) == "-42");  // integer digits are kept
  CHECK(formatSignificant(kNaN, 3) == "nan");
  CHECK(formatSignificant(kInf, 3) == "inf");
  CHECK(formatSignificant(-kInf, 3) == "-inf");
}

TEST_CASE("fixed-decimal formatting rounds and drops the sign of zero", "[report_tables]") {
  CHECK(formatFixed(3.14159, 2) == "3.14");
  CHECK(formatFixed(-0.001, 2) == "0.00");
  CHECK(formatFixed(-0.006, 2) == "-0.01");
  CHECK(formatFixed(1e6, 1) == "1000000.0");
  CHECK(formatFixed(7.0, 0) == "7");
  CHECK(formatFixed(kNaN, 2) == "nan");
  CHECK(formatFixed(-kInf, 2) == "-inf");
}

TEST_CASE("numeric cells are recognised", "[report_tables]") {
  CHECK(looksNumeric("-1.5"));
  CHECK(looksNumeric(" 2e-3 "));
  CHECK(looksNumeric("nan"));
  CHECK_FALSE(looksNumeric(""));
  CHECK_FALSE(looksNumeric("1.5 mm"));
  CHECK_FALSE(looksNumeric("x"));
}

TEST_CASE("a Markdown table pads columns and right-aligns numbers", "[report_tables]") {
  MarkdownTable t({"axis", "RMS [mm]", "note"});
  t.addRow({"x", "0.042", "a|b"});
  t.addRow({"y", "-1.5e-3", "line1\nline2"});
  t.addRow({"z"});
  CHECK(t.rowCount() == 3);
  CHECK(t.columnCount() == 3);
  const std::string expected =
      "| axis | RMS [mm] | note           |\n"
      "| :--- | -------: | :------------- |\n"
      "| x    |    0.042 | a\\|b           |\n"
      "| y    |  -1.5e-3 | line1<br>line2 |\n"
      "| z    |          |                |\n";
  CHECK(t.str() == expected);
}

TEST_CASE("Markdown alignment can be given and widths count characters", "[report_tables]") {
  MarkdownTable t({"k", "band", "n"}, {ColumnAlign::kCenter, ColumnAlign::kLeft, ColumnAlign::kAuto});
  t.addRow({"a", "±2σ", "12"});
  t.addRow({"bbbbb", "1", "x"});
  const std::string expected =
      "|   k   | band | n   |\n"
      "| :---: | :--- | :-- |\n"
      "|   a   | ±2σ  | 12  |\n"
      "| bbbbb | 1    | x   |\n";
  CHECK(t.str() == expected);
  CHECK(markdownCell("a|b\r\nc") == "a\\|b<br>c");
  CHECK_THROWS_AS(t.addRow({"1", "2", "3", "4"}), ToolError);
  CHECK_THROWS_AS(MarkdownTable({}), ToolError);
  CHECK_THROWS_AS(MarkdownTable({"a", "b"}, {ColumnAlign::kLeft}), ToolError);
}

TEST_CASE("CSV fields are quoted as RFC 4180 asks", "[report_tables]") {
  CHECK(csvField("plain text") == "plain text");
  CHECK(csvField("") == "");
  CHECK(csvField("a,b") == "\"a,b\"");
  CHECK(csvField("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csvField("two\nlines") == "\"two\nlines\"");
  CHECK(csvField("cr\r") == "\"cr\r\"");
  CHECK(csvField("\"") == "\"\"\"\"");
}

TEST_CASE("CSV numbers round-trip or take the asked digits and NaN is empty", "[report_tables]") {
  CHECK(csvNumber(0.1) == "0.1");
  CHECK(csvNumber(3.0) == "3");
  CHECK(csvNumber(-2.5e-9) == "-2.5e-09");
  CHECK(csvNumber(1.0 / 3.0, 3) == "0.333");
  CHECK(csvNumber(kNaN) == "");
  CHECK(csvNumber(kNaN, 4) == "");
  CHECK(csvNumber(kInf) == "inf");
  CHECK(csvNumber(-kInf) == "-inf");
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0), unit(-1.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    const double v = unit(rng) * std::pow(10.0, exponent(rng));
    const std::string text = csvNumber(v);
    INFO(text);
    CHECK(std::strtod(text.c_str(), nullptr) == v);
    CHECK(text.size() <= 24);
  }
}

TEST_CASE("a CSV document has a header and one line per row", "[report_tables]") {
  CsvWriter csv({"frame", "x_err_m", "note, free"});
  csv.integer(3).number(1.25e-4).text("ok, kept").endRow();
  csv.integer(4).number(kNaN).text("say \"no\"").endRow();
  csv.integer(5).number(0.123456, 2).empty().endRow();
  CHECK(csv.rowCount() == 3);
  CHECK(csv.str() ==
        "frame,x_err_m,\"note, free\"\n"
        "3,0.000125,\"ok, kept\"\n"
        "4,,\"say \"\"no\"\"\"\n"
        "5,0.12,\n");
  csv.integer(6);
  CHECK_THROWS_AS(csv.str(), ToolError);
  CHECK_THROWS_AS(csv.endRow(), ToolError);

  CsvWriter short_digits({"a", "b"}, 3);
  short_digits.addRow({1.0 / 3.0, kNaN});
  CHECK(short_digits.str() == "a,b\n0.333,\n");
  CHECK_THROWS_AS(CsvWriter({}), ToolError);
}

TEST_CASE("CSV from columns writes one row per index", "[report_tables]") {
  CHECK(csvFromColumns({"t", "e"}, {{0.0, 0.5}, {1e-3, kNaN}}) == "t,e\n0,0.001\n0.5,\n");
  CHECK(csvFromColumns({"t"}, {{}}) == "t\n");
  CHECK_THROWS_AS(csvFromColumns({"t", "e"}, {{0.0, 0.5}, {1.0}}), ToolError);
  CHECK_THROWS_AS(csvFromColumns({"t"}, {{0.0}, {1.0}}), ToolError);
}

}  // namespace fidpose::tools
