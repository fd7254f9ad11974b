// SPDX-License-Identifier: Apache-2.0
#include "camera/yaml_subset.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace fidpose {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t'; }

bool isControl(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f;
}

/// True for characters that end a plain scalar inside a flow sequence.
bool isFlowIndicator(char c) { return c == ',' || c == '[' || c == ']' || c == '{' || c == '}'; }

bool equalsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Numbers

bool parseYamlNumber(std::string_view text, double* value) {
  if (text.empty()) return false;
  bool negative = false;
  std::string_view body = text;
  if (body.front() == '+' || body.front() == '-') {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body.empty() || body.front() == '+' || body.front() == '-') return false;
  if (equalsNoCase(body, ".nan")) {
    *value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (equalsNoCase(body, ".inf")) {
    *value = negative ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  // Only digits, one point and an exponent: from_chars alone would also take "inf", "nan(...)".
  for (char c : body) {
    if (!((c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-')) return false;
  }
  double v = 0.0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (ec != std::errc() || end != body.data() + body.size()) return false;
  *value = negative ? -v : v;
  return true;
}

bool parseYamlInteger(std::string_view text, long long* value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return false;
  *value = v;
  return true;
}

// ---------------------------------------------------------------------------------------------------------
// Flow sequences

YamlFlowCursor::YamlFlowCursor(std::string_view text, int line, const char* field, int depth)
    : text_(text), line_(line), open_line_(line), field_(field), depth_(depth) {}

bool YamlFlowCursor::skipSpace(ReadError* error) {
  bool after_space = true;  // at '[' or ',' a comment may follow directly
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
      after_space = true;
    } else if (isSpace(c) || c == '\r') {
      ++pos_;
      after_space = true;
    } else if (c == '#' && after_space) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else if (isControl(c)) {
      *error = ReadError::failure(StatusCode::kParseError, line_, "%s: control character 0x%02x", field_,
                                  static_cast<unsigned>(static_cast<unsigned char>(c)));
      return false;
    } else {
      return true;
    }
  }
  // A final newline ends the last line; it does not start a new one.
  const int last_line = !text_.empty() && text_.back() == '\n' && line_ > open_line_ ? line_ - 1 : line_;
  *error =
      ReadError::failure(StatusCode::kParseError, last_line,
                         "%s: the '[' opened at line %d is not closed (end of input)", field_, open_line_);
  return false;
}

YamlFlowCursor::Step YamlFlowCursor::next(YamlItem* item, ReadError* error) {
  if (done_) return Step::kEnd;
  while (true) {
    if (!skipSpace(error)) return Step::kError;
    const char c = text_[pos_];
    if (c == ']') {
      ++pos_;
      done_ = true;
      return Step::kEnd;
    }
    if (!expect_item_) {
      if (c != ',') {
        *error = ReadError::failure(StatusCode::kParseError, line_, "%s: expected ',' or ']' before '%c'",
                                    field_, c);
        return Step::kError;
      }
      ++pos_;
      expect_item_ = true;
      if (!skipSpace(error)) return Step::kError;
      if (text_[pos_] == ',') {
        *error = ReadError::failure(StatusCode::kParseError, line_, "%s: empty item between commas", field_);
        return Step::kError;
      }
      continue;  // a trailing comma before ']' is allowed
    }
    if (c == ',') {
      *error = ReadError::failure(StatusCode::kParseError, line_, "%s: empty item before ','", field_);
      return Step::kError;
    }
    if (c == '{' || c == '}') {
      *error = ReadError::failure(StatusCode::kParseError, line_,
                                  "%s: flow mappings ({...}) are not supported", field_);
      return Step::kError;
    }
    YamlItem out;
    out.line = line_;
    const std::size_t start = pos_;
    if (c == '[') {
      if (depth_ + 1 >= kMaxDepth) {
        *error =
            ReadError::failure(StatusCode::kParseError, line_, "%s: sequences nested too deeply", field_);
        return Step::kError;
      }
      YamlFlowCursor inner(text_.substr(pos_), line_, field_, depth_ + 1);
      YamlItem ignored;
      Step s;
      while ((s = inner.next(&ignored, error)) == Step::kItem) {}
      if (s == Step::kError) return Step::kError;
      pos_ += inner.consumed();
      line_ = inner.line();
      out.text = text_.substr(start, pos_ - start);
      out.nested = true;
    } else if (c == '"' || c == '\'') {
      std::size_t q = pos_ + 1;
      while (q < text_.size() && text_[q] != '\n') {
        if (text_[q] == c) {
          if (c == '\'' && q + 1 < text_.size() && text_[q + 1] == '\'') {  // '' is a quote in '...'
            q += 2;
            continue;
          }
          break;
        }
        if (c == '"' && text_[q] == '\\') {
          *error = ReadError::failure(StatusCode::kParseError, line_,
                                      "%s: escape sequences are not supported", field_);
          return Step::kError;
        }
        ++q;
      }
      if (q >= text_.size() || text_[q] != c) {
        *error = ReadError::failure(StatusCode::kParseError, line_, "%s: unterminated string", field_);
        return Step::kError;
      }
      out.text = text_.substr(pos_ + 1, q - pos_ - 1);
      out.quoted = true;
      pos_ = q + 1;
    } else {
      std::size_t end = pos_;
      while (end < text_.size()) {
        const char d = text_[end];
        if (d == '\n' || d == '\r' || isFlowIndicator(d)) break;
        if (d == '#' && isSpace(text_[end - 1])) break;
        if (d == ':' && (end + 1 >= text_.size() || isSpace(text_[end + 1]) || text_[end + 1] == '\n')) {
          *error = ReadError::failure(StatusCode::kParseError, line_,
                                      "%s: 'key: value' inside a flow sequence is not supported", field_);
          return Step::kError;
        }
        if (isControl(d)) break;  // reported by skipSpace
        ++end;
      }
      pos_ = end;
      while (end > start && isSpace(text_[end - 1])) --end;
      out.text = text_.substr(start, end - start);
    }
    expect_item_ = false;
    *item = out;
    return Step::kItem;
  }
}

// ---------------------------------------------------------------------------------------------------------
// Document

const YamlNode* YamlDocument::find(const YamlNode& mapping, std::string_view key) const {
  if (mapping.kind != YamlKind::kMapping) return nullptr;
  for (const YamlNode* n = firstChild(mapping); n != nullptr; n = nextSibling(*n)) {
    if (n->key == key) return n;
  }
  return nullptr;
}

const YamlNode* YamlDocument::firstChild(const YamlNode& node) const {
  return node.first_child >= 0 && node.first_child < count_ ? &nodes_[node.first_child] : nullptr;
}

const YamlNode* YamlDocument::nextSibling(const YamlNode& node) const {
  return node.next_sibling >= 0 && node.next_sibling < count_ ? &nodes_[node.next_sibling] : nullptr;
}

YamlSequenceReader::YamlSequenceReader(const YamlDocument& document, const YamlNode& sequence)
    : document_(document), flow_(sequence.text, sequence.value_line, "") {
  if (sequence.kind != YamlKind::kSequence) return;
  is_flow_ = sequence.flow;
  if (!is_flow_) block_item_ = document_.firstChild(sequence);
}

bool YamlSequenceReader::next(YamlItem* item) {
  if (is_flow_) {
    ReadError ignored;  // the text was checked when the document was parsed
    return flow_.next(item, &ignored) == YamlFlowCursor::Step::kItem;
  }
  if (block_item_ == nullptr) return false;
  item->text = block_item_->text;
  item->line = block_item_->line;
  item->quoted = block_item_->quoted;
  item->nested = block_item_->kind == YamlKind::kSequence;
  block_item_ = document_.nextSibling(*block_item_);
  return true;
}

}  // namespace fidpose
