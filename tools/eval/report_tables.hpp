// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fidpose::tools {

/// `value` rounded to `digits` significant digits (1..17), trailing zeros kept since they carry the
/// precision: 0.012345 -> "0.0123", 1.5 -> "1.50" (3 digits). Integer digits are never dropped
/// (1234.6 -> "1235" with 3 digits); exponent form below 1e-4 or from 1e15 on ("1.23e-5", "4.00e16").
/// NaN gives "nan", infinities "inf" / "-inf"; a value that rounds to zero has no minus sign.
std::string formatSignificant(double value, int digits);

/// `value` with exactly `decimals` digits after the point (0..17): 3.14159 -> "3.14" (2), -0.001 -> "0.00"
/// (no minus sign on a rounded zero). NaN gives "nan", infinities "inf" / "-inf".
std::string formatFixed(double value, int decimals);

/// Column alignment of a Markdown table.
enum class ColumnAlign {
  kAuto,  ///< right when every non-empty cell of the column is a number, else left
  kLeft,
  kRight,
  kCenter,
};

/// A GitHub-flavoured Markdown table: header row, alignment row, body rows, columns padded to a common
/// width so the text reads as a table too. Cells are escaped (`|` as `\|`, a newline as `<br>`).
///
///     MarkdownTable t({"axis", "RMS [mm]", "bias [mm]"});
///     t.addRow({"x", formatSignificant(0.0421, 3), formatFixed(-0.004, 3)});
///     t.str();  // | axis | RMS [mm] | bias [mm] |\n| :--- | -------: | --------: |\n| x    | ...
class MarkdownTable {
 public:
  /// Columns named by `header`; `align` gives one alignment per column, or is empty for all kAuto.
  /// Throws ToolError when the header is empty or `align` has another length.
  explicit MarkdownTable(std::vector<std::string> header, std::vector<ColumnAlign> align = {});

  /// Appends a row; missing trailing cells are empty. Throws ToolError when there are more cells than
  /// columns.
  void addRow(std::vector<std::string> cells);

  [[nodiscard]] size_t rowCount() const { return rows_.size(); }
  [[nodiscard]] size_t columnCount() const { return header_.size(); }

  /// The table as Markdown lines, each ending in '\n'.
  [[nodiscard]] std::string str() const;

 private:
  [[nodiscard]] ColumnAlign resolvedAlign(size_t column) const;

  std::vector<std::string> header_;
  std::vector<ColumnAlign> align_;
  std::vector<std::vector<std::string>> rows_;
};

/// True when `text` (spaces around it ignored) reads entirely as a number ("-1.5", "2e-3", "nan", "inf").
bool looksNumeric(std::string_view text);

/// `text` escaped for a Markdown table cell: `|` as `\|`, a newline as `<br>` (carriage returns dropped).
std::string markdownCell(std::string_view text);

/// `text` as one CSV field (RFC 4180): quoted when it holds a comma, a double quote, CR or LF, with
/// quotes doubled; otherwise unchanged.
std::string csvField(std::string_view text);

/// A number as a CSV field: NaN as an empty field; with significant <= 0 the shortest text that reads back
/// to the same double (round trip, at most 17 significant digits: 0.1 -> "0.1"), otherwise that many
/// significant digits (%.*g). Infinities are written "inf" / "-inf".
std::string csvNumber(double value, int significant = 0);

/// A CSV document built row by row: a header line, then one line per row, fields separated by commas,
/// lines ending in '\n' (RFC 4180 names CRLF; every common reader takes both, and LF keeps files diffable).
///
///     CsvWriter csv({"frame", "x_err_m", "note"});
///     csv.integer(3).number(1.25e-4).text("ok, kept").endRow();
///     csv.str();  // frame,x_err_m,note\n3,0.000125,"ok, kept"\n
class CsvWriter {
 public:
  /// Columns named by `header`; numbers are written with `significant` digits (<= 0: round trip).
  /// Throws ToolError when the header is empty.
  explicit CsvWriter(std::vector<std::string> header, int significant = 0);

  /// Appends a text field to the current row.
  CsvWriter& text(std::string_view value);
  /// Appends a number with the writer's precision (NaN as an empty field).
  CsvWriter& number(double value);
  /// Appends a number with `significant` digits (<= 0: round trip; NaN as an empty field).
  CsvWriter& number(double value, int significant);
  /// Appends an integer.
  CsvWriter& integer(long long value);
  /// Appends an empty field.
  CsvWriter& empty();
  /// Ends the current row. Throws ToolError when it does not have one field per column.
  void endRow();
  /// Appends a whole row of numbers (one per column) with the writer's precision.
  void addRow(const std::vector<double>& values);

  [[nodiscard]] size_t rowCount() const { return rows_; }
  /// The document so far. Throws ToolError when a row was started and not ended.
  [[nodiscard]] const std::string& str() const;

 private:
  void addField(const std::string& field);

  size_t columns_ = 0;
  int significant_ = 0;
  size_t fields_in_row_ = 0;
  size_t rows_ = 0;
  std::string out_;
};

/// A CSV document from equally long numeric columns (e.g. per-frame errors), one header name per
/// column. Throws ToolError when the counts or lengths differ.
std::string csvFromColumns(const std::vector<std::string>& header,
                           const std::vector<std::vector<double>>& columns, int significant = 0);

}  // namespace fidpose::tools
