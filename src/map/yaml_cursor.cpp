// SPDX-License-Identifier: Apache-2.0
#include "map/yaml_cursor.hpp"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace fidpose::map_yaml {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t'; }
bool isLineEnd(char c) { return c == '\n' || c == '\r' || c == '\0'; }
bool isKeyStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isKeyChar(char c) { return isKeyStart(c) || (c >= '0' && c <= '9'); }

// The text from `s` to the end of its line, at most 24 bytes, for error messages.
int snippetLength(std::string_view s) {
  std::size_t n = 0;
  while (n < s.size() && n < 24 && s[n] != '\n' && s[n] != '\r') ++n;
  return static_cast<int>(n);
}

}  // namespace

bool Cursor::atComment() const {
  return peek() == '#' && (pos_ == 0 || isSpace(text_[pos_ - 1]) || text_[pos_ - 1] == '\n');
}

void Cursor::nextLine() {
  while (!atEnd() && text_[pos_] != '\n') ++pos_;
  if (!atEnd()) {
    ++pos_;
    ++line_;
  }
}

void Cursor::skipBlankLines() {
  while (!atEnd()) {
    std::size_t p = pos_;
    while (p < text_.size() && isSpace(text_[p])) ++p;
    const char c = p < text_.size() ? text_[p] : '\0';
    if (c == '\n' || c == '\r' || c == '#' || c == '\0') {
      nextLine();
    } else {
      return;
    }
  }
}

bool Cursor::readIndent(int* columns) {
  int n = 0;
  while (peek() == ' ') {
    ++pos_;
    ++n;
  }
  *columns = n;
  if (peek() == '\t')
    return fail(StatusCode::kParseError, line_, "", "tab in indentation (indent with spaces)");
  return true;
}

bool Cursor::atDash() const { return peek() == '-' && (isSpace(peek(1)) || isLineEnd(peek(1))); }

void Cursor::consumeDash(int indent, int* content_column) {
  ++pos_;
  int column = indent + 1;
  while (isSpace(peek())) {
    ++pos_;
    ++column;
  }
  *content_column = column;
}

bool Cursor::readKey(std::string_view* key) {
  const std::size_t start = pos_;
  if (!isKeyStart(peek())) {
    const std::string_view rest = text_.substr(pos_);
    return fail(StatusCode::kParseError, line_, "", "expected a key ('key: value'), found '%.*s'",
                snippetLength(rest), rest.data());
  }
  while (isKeyChar(peek())) ++pos_;
  *key = text_.substr(start, pos_ - start);
  if (peek() != ':' || !(isSpace(peek(1)) || isLineEnd(peek(1)))) {
    const std::string_view rest = text_.substr(start);
    return fail(StatusCode::kParseError, line_, "",
                "expected 'key: value' (a space after the colon), found '%.*s'", snippetLength(rest),
                rest.data());
  }
  ++pos_;
  return true;
}

void Cursor::skipSpaces() {
  while (isSpace(peek())) ++pos_;
}

void Cursor::skipFlowSpace() {
  for (;;) {
    const char c = peek();
    if (isSpace(c) || c == '\r') {
      ++pos_;
    } else if (c == '\n') {
      ++pos_;
      ++line_;
    } else if (atComment()) {
      while (!atEnd() && peek() != '\n') ++pos_;
    } else {
      return;
    }
  }
}

bool Cursor::readScalar(Token* token, bool flow, const char* field) {
  skipSpaces();
  token->line = line_;
  token->quoted = false;
  const char c = peek();
  if (c == '"') {
    const std::size_t start = ++pos_;
    while (peek() != '"') {
      if (isLineEnd(peek())) {
        return fail(StatusCode::kParseError, token->line, field,
                    "unterminated string (a closing '\"' on the same line)");
      }
      if (peek() == '\\') ++pos_;
      ++pos_;
    }
    token->text = text_.substr(start, pos_ - start);
    token->quoted = true;
    ++pos_;
    return true;
  }
  if (c == '\'') {
    return fail(StatusCode::kParseError, line_, field,
                "single-quoted strings are not supported (use double quotes)");
  }
  if (c == '[' || c == '{' || c == '&' || c == '*' || c == '!' || c == '|' || c == '>' || c == '%' ||
      c == '@' || c == '`' || (flow && (c == ']' || c == '}'))) {
    if (flow && (c == ']' || c == '}')) {
      return fail(StatusCode::kParseError, line_, field, "missing value before '%c'", c);
    }
    return fail(StatusCode::kParseError, line_, field, "a value may not start with '%c' here", c);
  }
  const std::size_t start = pos_;
  std::size_t end = pos_;
  for (;;) {
    const char d = peek();
    if (isLineEnd(d) || atComment() || (flow && (d == ',' || d == ']' || d == '}'))) break;
    if (d == ':' && (isSpace(peek(1)) || isLineEnd(peek(1)))) {
      return fail(StatusCode::kParseError, line_, field, "a value holding ': ' must be double-quoted");
    }
    ++pos_;
    if (!isSpace(d)) end = pos_;
  }
  token->text = text_.substr(start, end - start);
  return true;
}

bool Cursor::readNumberList(NumberList* list, const char* field) {
  *list = NumberList{};
  skipSpaces();
  list->line = line_;
  if (peek() != '[') {
    return fail(StatusCode::kParseError, line_, field, "must be a list of numbers in brackets, [a, b, ...]");
  }
  ++pos_;
  int depth = 1;
  int row_length = -1;  // length of the first nested row
  int current_row = 0;  // numbers in the row being read
  bool expect_value = true;
  bool flat_numbers = false;
  for (;;) {
    skipFlowSpace();
    const char c = peek();
    if (atEnd()) return fail(StatusCode::kParseError, list->line, field, "unterminated '[' (no closing ']')");
    if (c == ']') {
      if (expect_value && (depth == 2 ? current_row > 0 : list->count + list->rows > 0)) {
        return fail(StatusCode::kParseError, line_, field, "missing value before ']'");
      }
      ++pos_;
      if (depth == 1) return true;
      depth = 1;
      if (row_length < 0) row_length = current_row;
      if (current_row != row_length || flat_numbers) list->ragged = true;
      ++list->rows;
      expect_value = false;
      continue;
    }
    if (!expect_value) {
      if (c != ',') return fail(StatusCode::kParseError, line_, field, "expected ',' or ']' in the list");
      ++pos_;
      expect_value = true;
      continue;
    }
    if (c == '[') {
      if (depth == 2) return fail(StatusCode::kParseError, line_, field, "lists nested too deeply");
      ++pos_;
      depth = 2;
      current_row = 0;
      continue;
    }
    Token t;
    if (!readScalar(&t, true, field)) return false;
    double v = 0.0;
    if (!parseNumber(t, field, &v)) return false;
    if (list->count >= NumberList::kMaxValues) {
      return fail(StatusCode::kParseError, t.line, field, "too many numbers (at most %d)",
                  NumberList::kMaxValues);
    }
    list->values[list->count++] = v;
    if (depth == 2) {
      ++current_row;
    } else {
      flat_numbers = true;
    }
    if (flat_numbers && list->rows > 0) list->ragged = true;
    expect_value = false;
  }
}

bool Cursor::endOfLine(const char* field) {
  skipSpaces();
  if (atComment()) {
    while (!atEnd() && peek() != '\n') ++pos_;
  }
  if (peek() == '\r') ++pos_;
  if (atEnd()) return true;
  if (peek() == '\n') {
    ++pos_;
    ++line_;
    return true;
  }
  const std::string_view rest = text_.substr(pos_);
  return fail(StatusCode::kParseError, line_, field, "unexpected text after the value: '%.*s'",
              snippetLength(rest), rest.data());
}

bool Cursor::parseNumber(const Token& token, const char* field, double* value) {
  std::string_view s = token.text;
  if (token.quoted)
    return fail(StatusCode::kParseError, token.line, field, "must be a number, not a quoted string");
  if (s.empty()) return fail(StatusCode::kParseError, token.line, field, "missing value (a number)");
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *value, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    return fail(StatusCode::kParseError, token.line, field, "'%.*s' is out of the range of a double",
                static_cast<int>(token.text.size()), token.text.data());
  }
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    return fail(StatusCode::kParseError, token.line, field, "'%.*s' is not a number",
                static_cast<int>(token.text.size()), token.text.data());
  }
  if (!std::isfinite(*value)) {
    return fail(StatusCode::kParseError, token.line, field, "'%.*s' is not a finite number",
                static_cast<int>(token.text.size()), token.text.data());
  }
  return true;
}

bool Cursor::parseInteger(const Token& token, const char* field, std::int64_t* value) {
  std::string_view s = token.text;
  if (token.quoted)
    return fail(StatusCode::kParseError, token.line, field, "must be an integer, not a quoted string");
  if (s.empty()) return fail(StatusCode::kParseError, token.line, field, "missing value (an integer)");
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *value, 10);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    return fail(StatusCode::kParseError, token.line, field, "'%.*s' is not an integer",
                static_cast<int>(token.text.size()), token.text.data());
  }
  return true;
}

bool Cursor::decodeString(const Token& token, const char* field, char* out, std::size_t capacity,
                          std::size_t* length) {
  std::size_t n = 0;
  const std::string_view s = token.text;
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (token.quoted && c == '\\') {
      const char e = i + 1 < s.size() ? s[i + 1] : '\0';
      if (e != '"' && e != '\\') {
        return fail(StatusCode::kParseError, token.line, field,
                    "unsupported escape in a string (only \\\" and \\\\)");
      }
      c = e;
      ++i;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      return fail(StatusCode::kParseError, token.line, field, "control character in a string");
    }
    if (n >= capacity) {
      return fail(StatusCode::kParseError, token.line, field, "longer than %zu bytes", capacity);
    }
    out[n++] = c;
  }
  *length = n;
  return true;
}

bool Cursor::fail(StatusCode code, int line, const char* field, const char* format, ...) {
  if (!error_->ok()) return false;
  error_->code = code;
  error_->line = line;
  error_->marker = marker_;
  std::snprintf(error_->field, sizeof(error_->field), "%s", field ? field : "");
  char* out = error_->message;
  std::size_t room = sizeof(error_->message);
  auto advance = [&](int written) {
    const std::size_t w = written < 0 ? 0 : static_cast<std::size_t>(written);
    const std::size_t step = w < room ? w : room - 1;
    out += step;
    room -= step;
  };
  if (line > 0) advance(std::snprintf(out, room, "line %d: ", line));
  if (marker_ >= 0) {
    advance(
        std::snprintf(out, room, "markers[%d]%s%s: ", marker_, error_->field[0] ? "." : "", error_->field));
  } else if (error_->field[0]) {
    advance(std::snprintf(out, room, "%s: ", error_->field));
  }
  va_list args;
  va_start(args, format);
  std::vsnprintf(out, room, format, args);
  va_end(args);
  return false;
}

}  // namespace fidpose::map_yaml
