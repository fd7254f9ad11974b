// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/report_tables.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

namespace {

std::string nonFinite(double value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

// "-0.00" and the like (a negative value rounded to zero) lose their sign.
void dropSignOfZero(std::string& s) {
  if (s.empty() || s[0] != '-') return;
  const bool all_zero = std::all_of(s.begin() + 1, s.end(), [](char c) { return c == '0' || c == '.'; });
  if (all_zero) s.erase(0, 1);
}

std::string printfDouble(const char* format, int precision, double value) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, format, precision, value);
  if (n >= 0 && static_cast<size_t>(n) < sizeof buf) return std::string(buf, static_cast<size_t>(n));
  std::string big(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(big.data(), big.size(), format, precision, value);
  big.resize(static_cast<size_t>(n));
  return big;
}

size_t displayLength(std::string_view text) {
  return static_cast<size_t>(std::count_if(
      text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

}  // namespace

std::string formatSignificant(double value, int digits) {
  if (!std::isfinite(value)) return nonFinite(value);
  digits = std::clamp(digits, 1, 17);
  // %e rounds to the asked digits first, so the exponent is the one of the rounded value (9.996 -> 1.00e+01).
  const std::string e_form = printfDouble("%.*e", digits - 1, value);
  const size_t e_pos = e_form.find('e');
  const int exponent = value == 0.0 ? 0 : std::atoi(e_form.c_str() + e_pos + 1);
  std::string s;
  if (exponent < -4 || exponent >= 15) {
    s = e_form.substr(0, e_pos) + "e" + std::to_string(exponent);
  } else {
    s = printfDouble("%.*f", std::max(0, digits - 1 - exponent), value);
  }
  dropSignOfZero(s);
  return s;
}

std::string formatFixed(double value, int decimals) {
  if (!std::isfinite(value)) return nonFinite(value);
  std::string s = printfDouble("%.*f", std::clamp(decimals, 0, 17), value);
  dropSignOfZero(s);
  return s;
}

bool looksNumeric(std::string_view text) {
  const std::string t(trimmed(text));
  if (t.empty()) return false;
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}

std::string markdownCell(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += "<br>";
    } else if (c != '\r') {
      out += c;
    }
  }
  return out;
}

MarkdownTable::MarkdownTable(std::vector<std::string> header, std::vector<ColumnAlign> align)
    : header_(std::move(header)), align_(std::move(align)) {
  if (header_.empty()) throw ToolError("Markdown table: no column");
  if (align_.empty()) align_.assign(header_.size(), ColumnAlign::kAuto);
  if (align_.size() != header_.size()) {
    throw ToolError("Markdown table: " + std::to_string(align_.size()) + " alignments for " +
                    std::to_string(header_.size()) + " columns");
  }
}

void MarkdownTable::addRow(std::vector<std::string> cells) {
  if (cells.size() > header_.size()) {
    throw ToolError("Markdown table: a row of " + std::to_string(cells.size()) + " cells for " +
                    std::to_string(header_.size()) + " columns");
  }
  cells.resize(header_.size());
  rows_.push_back(std::move(cells));
}

ColumnAlign MarkdownTable::resolvedAlign(size_t column) const {
  if (align_[column] != ColumnAlign::kAuto) return align_[column];
  bool any = false;
  for (const std::vector<std::string>& row : rows_) {
    if (trimmed(row[column]).empty()) continue;
    if (!looksNumeric(row[column])) return ColumnAlign::kLeft;
    any = true;
  }
  return any ? ColumnAlign::kRight : ColumnAlign::kLeft;
}

std::string MarkdownTable::str() const {
  const size_t n = header_.size();
  std::vector<std::string> head(n);
  std::vector<std::vector<std::string>> body(rows_.size(), std::vector<std::string>(n));
  std::vector<size_t> width(n, 3);
  std::vector<ColumnAlign> align(n);
  for (size_t c = 0; c < n; ++c) {
    align[c] = resolvedAlign(c);
    head[c] = markdownCell(header_[c]);
    width[c] = std::max(width[c], displayLength(head[c]));
    for (size_t r = 0; r < rows_.size(); ++r) {
      body[r][c] = markdownCell(rows_[r][c]);
      width[c] = std::max(width[c], displayLength(body[r][c]));
    }
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (size_t c = 0; c < n; ++c) {
      const size_t gap = width[c] - displayLength(cells[c]);
      size_t before = 0;
      if (align[c] == ColumnAlign::kRight) before = gap;
      if (align[c] == ColumnAlign::kCenter) before = gap / 2;
      out += ' ' + std::string(before, ' ') + cells[c] + std::string(gap - before, ' ') + " |";
    }
    return out + '\n';
  };
  std::string out = line(head);
  out += '|';
  for (size_t c = 0; c < n; ++c) {
    std::string rule(width[c], '-');
    if (align[c] == ColumnAlign::kLeft || align[c] == ColumnAlign::kCenter) rule.front() = ':';
    if (align[c] == ColumnAlign::kRight || align[c] == ColumnAlign::kCenter) rule.back() = ':';
    out += ' ' + rule + " |";
  }
  out += '\n';
  for (const std::vector<std::string>& row : body) out += line(row);
  return out;
}

std::string csvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string csvNumber(double value, int significant) {
  if (std::isnan(value)) return {};
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (significant > 0) return printfDouble("%.*g", std::min(significant, 17), value);
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

CsvWriter::CsvWriter(std::vector<std::string> header, int significant)
    : columns_(header.size()), significant_(significant) {
  if (header.empty()) throw ToolError("CSV: no column");
  for (const std::string& name : header) text(name);
  endRow();
  rows_ = 0;  // the header is not a data row
}

void CsvWriter::addField(const std::string& field) {
  if (fields_in_row_ > 0) out_ += ',';
  out_ += field;
  ++fields_in_row_;
}

CsvWriter& CsvWriter::text(std::string_view value) {
  addField(csvField(value));
  return *this;
}

CsvWriter& CsvWriter::number(double value) { return number(value, significant_); }

CsvWriter& CsvWriter::number(double value, int significant) {
  addField(csvNumber(value, significant));
  return *this;
}

CsvWriter& CsvWriter::integer(long long value) {
  addField(std::to_string(value));
  return *this;
}

CsvWriter& CsvWriter::empty() {
  addField({});
  return *this;
}

void CsvWriter::endRow() {
  if (fields_in_row_ != columns_) {
    throw ToolError("CSV: row " + std::to_string(rows_ + 1) + " has " + std::to_string(fields_in_row_) +
                    " fields for " + std::to_string(columns_) + " columns");
  }
  out_ += '\n';
  fields_in_row_ = 0;
  ++rows_;
}

void CsvWriter::addRow(const std::vector<double>& values) {
  for (double v : values) number(v);
  endRow();
}

const std::string& CsvWriter::str() const {
  if (fields_in_row_ != 0) throw ToolError("CSV: row " + std::to_string(rows_ + 1) + " was not ended");
  return out_;
}

std::string csvFromColumns(const std::vector<std::string>& header,
                           const std::vector<std::vector<double>>& columns, int significant) {
  if (header.size() != columns.size()) {
    throw ToolError("CSV: " + std::to_string(header.size()) + " column names for " +
                    std::to_string(columns.size()) + " columns");
  }
  CsvWriter csv(header, significant);
  const size_t rows = columns.empty() ? 0 : columns.front().size();
  for (size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].size() != rows) {
      throw ToolError("CSV: column \"" + header[c] + "\" has " + std::to_string(columns[c].size()) +
                      " values, the first one " + std::to_string(rows));
    }
  }
  for (size_t r = 0; r < rows; ++r) {
    for (const std::vector<double>& column : columns) csv.number(column[r]);
    csv.endRow();
  }
  return csv.str();
}

}  // namespace fidpose::tools
