// SPDX-License-Identifier: Apache-2.0
// The block structure of YamlDocument: lines, indentation, keys, values (flow sequences in yaml_subset.cpp).
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "camera/yaml_subset.hpp"

namespace fidpose {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t'; }

/// One physical line of the input, comments and trailing blanks cut off.
struct Line {
  std::size_t begin = 0;    ///< first byte of the line
  std::size_t content = 0;  ///< first non-blank byte
  std::size_t end = 0;      ///< one past the last byte of the content (comment and blanks excluded)
  std::size_t next = 0;     ///< first byte of the following line
  int number = 0;           ///< 1-based
  int indent = 0;           ///< leading spaces
  bool eof = true;          ///< no more lines
  [[nodiscard]] bool blank() const { return content >= end; }
};

}  // namespace

/// Recursive-descent parser of YamlDocument's block structure.
class YamlParser {
 public:
  YamlParser(std::string_view text, YamlDocument* doc) : text_(text), doc_(doc) {}

  ReadError run();

 private:
  bool readLine(std::size_t pos, int number, Line* line);
  bool peek(Line* line);
  void advance(const Line& line) {
    pos_ = line.next;
    line_no_ = line.number + 1;
  }
  [[nodiscard]] std::string_view content(const Line& l) const {
    return text_.substr(l.content, l.end - l.content);
  }
  [[nodiscard]] static bool isItem(std::string_view c) {
    return c == "-" || (c.size() >= 2 && c[0] == '-' && c[1] == ' ');
  }

  int newNode(int parent, int* last_child, int line);
  bool parseMapping(int parent, int indent, int depth);
  bool parseBlockSequence(int node, int indent, int depth);
  bool parseValue(int node, const Line& line, std::size_t pos, int indent, int depth, bool in_sequence);
  bool parseInline(int node, const Line& line, std::size_t pos, bool in_sequence);
  bool fail(int line, const char* what);
  bool failDuplicate(int line, std::string_view key, int first_line);
  std::size_t pushPath(std::string_view key);
  void popPath(std::size_t len) {
    path_len_ = len;
    path_[len] = '\0';
  }

  std::string_view text_;
  YamlDocument* doc_;
  std::size_t pos_ = 0;
  int line_no_ = 1;
  ReadError error_;
  char path_[YamlDocument::kMaxPath] = {};
  std::size_t path_len_ = 0;
};

bool YamlParser::fail(int line, const char* what) {
  if (error_.ok()) {
    error_ = path_len_ > 0 ? ReadError::failure(StatusCode::kParseError, line, "%s: %s", path_, what)
                           : ReadError::failure(StatusCode::kParseError, line, "%s", what);
  }
  return false;
}

bool YamlParser::failDuplicate(int line, std::string_view key, int first_line) {
  if (error_.ok()) {
    error_ = ReadError::failure(StatusCode::kParseError, line, "%s%sduplicate key '%.*s' (first at line %d)",
                                path_, path_len_ > 0 ? ": " : "", static_cast<int>(key.size()), key.data(),
                                first_line);
  }
  return false;
}

std::size_t YamlParser::pushPath(std::string_view key) {
  const std::size_t old = path_len_;
  const int n = std::snprintf(path_ + path_len_, sizeof(path_) - path_len_, "%s%.*s",
                              path_len_ > 0 ? "." : "", static_cast<int>(key.size()), key.data());
  if (n > 0) path_len_ = std::min(sizeof(path_) - 1, path_len_ + static_cast<std::size_t>(n));
  return old;
}

bool YamlParser::readLine(std::size_t pos, int number, Line* line) {
  *line = Line{};
  line->number = number;
  if (pos >= text_.size()) return true;
  line->eof = false;
  line->begin = pos;
  std::size_t nl = text_.find('\n', pos);
  if (nl == std::string_view::npos) nl = text_.size();
  line->next = nl < text_.size() ? nl + 1 : nl;
  std::size_t p = pos;
  while (p < nl && text_[p] == ' ') ++p;
  if (p < nl && text_[p] == '\t') {
    // A tab before any content is indentation (YAML forbids it); on an otherwise blank line it is harmless.
    std::size_t q = p;
    while (q < nl && isSpace(text_[q])) ++q;
    if (q < nl && text_[q] != '\r' && text_[q] != '#') return fail(number, "tab in indentation (use spaces)");
  }
  line->indent = static_cast<int>(p - pos);
  line->content = p;
  // Cut the comment: '#' at the start or after a blank, outside quotes.
  char quote = 0;
  std::size_t end = nl;
  for (std::size_t q = p; q < nl; ++q) {
    const char c = text_[q];
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && !(c == '\r' && q + 1 == nl)) || u == 0x7f) {
      char msg[40];
      std::snprintf(msg, sizeof(msg), "control character 0x%02x", static_cast<unsigned>(u));
      return fail(number, msg);
    }
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      if (q == p || isSpace(text_[q - 1]) || text_[q - 1] == ':' || text_[q - 1] == '[' ||
          text_[q - 1] == ',' || text_[q - 1] == '-') {
        quote = c;
      }
    } else if (c == '#' && (q == p || isSpace(text_[q - 1]))) {
      end = q;
      break;
    }
  }
  while (end > p && (isSpace(text_[end - 1]) || text_[end - 1] == '\r')) --end;
  line->end = end;
  return true;
}

bool YamlParser::peek(Line* line) {
  std::size_t pos = pos_;
  int number = line_no_;
  while (true) {
    if (!readLine(pos, number, line)) return false;
    if (line->eof || !line->blank()) return true;
    pos = line->next;
    ++number;
  }
}

int YamlParser::newNode(int parent, int* last_child, int line) {
  if (doc_->count_ >= YamlDocument::kMaxNodes) {
    fail(line, "too many keys and sequence items for the parser's fixed capacity");
    return -1;
  }
  const int index = doc_->count_++;
  doc_->nodes_[index] = YamlNode{};
  doc_->nodes_[index].line = line;
  doc_->nodes_[index].value_line = line;
  if (*last_child < 0) {
    doc_->nodes_[parent].first_child = index;
  } else {
    doc_->nodes_[*last_child].next_sibling = index;
  }
  *last_child = index;
  return index;
}

ReadError YamlParser::run() {
  doc_->count_ = 1;
  doc_->nodes_[0] = YamlNode{};
  doc_->nodes_[0].kind = YamlKind::kMapping;
  doc_->nodes_[0].line = 1;
  if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
  // Binary input is reported as such before any syntax error it would also cause.
  int number = 1;
  for (std::size_t i = pos_; i < text_.size(); ++i) {
    const auto u = static_cast<unsigned char>(text_[i]);
    if (u == '\n') {
      ++number;
    } else if ((u < 0x20 && u != '\t' && !(u == '\r' && i + 1 < text_.size() && text_[i + 1] == '\n')) ||
               u == 0x7f) {
      char msg[64];
      std::snprintf(msg, sizeof(msg), "control character 0x%02x (not a text file?)",
                    static_cast<unsigned>(u));
      fail(number, msg);
      doc_->count_ = 0;
      return error_;
    }
  }
  Line l;
  bool ok = peek(&l);
  if (ok && !l.eof && text_[l.content] == '%') {
    const std::string_view d = content(l);
    if (!(d == "%YAML:1.0" || d.substr(0, 8) == "%YAML 1.")) {
      ok = fail(l.number, "unsupported directive (expected %YAML:1.0 or %YAML 1.x)");
    } else {
      advance(l);
      ok = peek(&l);
    }
  }
  if (ok && !l.eof && content(l) == "---") {
    advance(l);
    ok = peek(&l);
  }
  if (ok && l.eof) ok = fail(l.number, "no 'key: value' lines (empty or truncated input)");
  if (ok) ok = parseMapping(0, l.indent, 0);
  if (ok) ok = peek(&l);
  if (ok && !l.eof) {
    const std::string_view c = content(l);
    if (c == "...") {
      advance(l);
      ok = peek(&l);
      if (ok && !l.eof) ok = fail(l.number, "content after the end of the document ('...')");
    } else if (c == "---") {
      ok = fail(l.number, "a second document is not supported");
    } else {
      ok = fail(l.number, "unexpected indentation");
    }
  }
  if (!ok) {
    doc_->count_ = 0;
    doc_->nodes_[0] = YamlNode{};
    return error_;
  }
  return ReadError::success();
}

bool YamlParser::parseMapping(int parent, int indent, int depth) {
  if (depth >= YamlDocument::kMaxDepth) return fail(line_no_, "mappings nested too deeply");
  doc_->nodes_[parent].kind = YamlKind::kMapping;
  int last = -1;
  Line l;
  while (true) {
    if (!peek(&l)) return false;
    if (l.eof || l.indent < indent) return true;
    const std::string_view c = content(l);
    if (l.indent == 0 && (c == "---" || c == "...")) return true;
    if (l.indent > indent) return fail(l.number, "unexpected indentation");
    if (isItem(c)) return fail(l.number, "a sequence item '-' where a key was expected");
    // The key: up to the first ':' followed by a blank or the end of the line.
    std::size_t key_begin = l.content, key_end = 0, after = 0;
    if (c[0] == '"' || c[0] == '\'') {
      const std::size_t close = c.find(c[0], 1);
      if (close == std::string_view::npos) return fail(l.number, "unterminated quoted key");
      key_begin = l.content + 1;
      key_end = l.content + close;
      std::size_t p = l.content + close + 1;
      while (p < l.end && isSpace(text_[p])) ++p;
      if (p >= l.end || text_[p] != ':') return fail(l.number, "expected ':' after the quoted key");
      after = p + 1;
    } else {
      if (std::strchr("[]{}&*!|>%@`,?", c[0]) != nullptr) return fail(l.number, "expected 'key: value'");
      for (std::size_t p = l.content; p < l.end; ++p) {
        if (text_[p] == ':' && (p + 1 == l.end || isSpace(text_[p + 1]))) {
          key_end = p;
          after = p + 1;
          break;
        }
      }
      if (after == 0) return fail(l.number, "expected 'key: value'");
      while (key_end > key_begin && isSpace(text_[key_end - 1])) --key_end;
    }
    if (after < l.end && !isSpace(text_[after])) return fail(l.number, "expected a blank after ':'");
    const std::string_view key = text_.substr(key_begin, key_end - key_begin);
    if (key.empty()) return fail(l.number, "empty key");
    for (const YamlNode* n = doc_->firstChild(doc_->nodes_[parent]); n != nullptr;
         n = doc_->nextSibling(*n)) {
      if (n->key == key) return failDuplicate(l.number, key, n->line);
    }
    const int node = newNode(parent, &last, l.number);
    if (node < 0) return false;
    doc_->nodes_[node].key = key;
    const std::size_t saved = pushPath(key);
    std::size_t p = after;
    while (p < l.end && isSpace(text_[p])) ++p;
    if (!parseValue(node, l, p, indent, depth, false)) return false;
    popPath(saved);
  }
}

bool YamlParser::parseValue(int node, const Line& line, std::size_t pos, int indent, int depth,
                            bool in_sequence) {
  YamlNode& n = doc_->nodes_[node];
  if (pos < line.end && text_[pos] == '!') {
    if (pos + 1 >= line.end || text_[pos + 1] != '!')
      return fail(line.number, "only '!!' tags are supported");
    std::size_t e = pos + 2;
    while (e < line.end && !isSpace(text_[e])) ++e;
    if (e == pos + 2) return fail(line.number, "empty tag");
    n.tag = text_.substr(pos + 2, e - pos - 2);
    pos = e;
    while (pos < line.end && isSpace(text_[pos])) ++pos;
  }
  if (pos < line.end) return parseInline(node, line, pos, in_sequence);
  if (in_sequence) return fail(line.number, "nested blocks inside sequence items are not supported");
  advance(line);
  Line next;
  if (!peek(&next)) return false;
  if (next.eof) return true;
  const bool item = isItem(content(next));
  if (item && next.indent >= indent) {
    n.value_line = next.number;
    return parseBlockSequence(node, next.indent, depth + 1);
  }
  if (next.indent > indent) {
    n.value_line = next.number;
    return parseMapping(node, next.indent, depth + 1);
  }
  return true;  // null value
}

bool YamlParser::parseInline(int node, const Line& line, std::size_t pos, bool in_sequence) {
  YamlNode& n = doc_->nodes_[node];
  n.value_line = line.number;
  const char c = text_[pos];
  if (c == '[') {
    YamlFlowCursor cursor(text_.substr(pos), line.number, path_len_ > 0 ? path_ : "sequence");
    YamlItem item;
    YamlFlowCursor::Step s;
    int count = 0;
    while ((s = cursor.next(&item, &error_)) == YamlFlowCursor::Step::kItem) ++count;
    if (s == YamlFlowCursor::Step::kError) return false;
    n.kind = YamlKind::kSequence;
    n.flow = true;
    n.item_count = count;
    n.text = text_.substr(pos, cursor.consumed());
    // The rest of the line holding ']' must be blank or a comment.
    Line last;
    const std::size_t close = pos + cursor.consumed();
    std::size_t line_start = text_.rfind('\n', close - 1);
    line_start = line_start == std::string_view::npos ? 0 : line_start + 1;
    if (!readLine(line_start, cursor.line(), &last)) return false;
    if (close < last.end) return fail(cursor.line(), "unexpected text after ']'");
    advance(last);
    return true;
  }
  if (c == '{') return fail(line.number, "flow mappings ({...}) are not supported");
  if (c == '|' || c == '>') return fail(line.number, "block scalars ('|', '>') are not supported");
  if (c == '&' || c == '*') return fail(line.number, "anchors and aliases are not supported");
  if (c == '"' || c == '\'') {
    std::size_t q = pos + 1;
    while (q < line.next && text_[q] != '\n') {
      if (text_[q] == c) {
        if (c == '\'' && q + 1 < text_.size() && text_[q + 1] == '\'') {
          q += 2;
          continue;
        }
        break;
      }
      if (c == '"' && text_[q] == '\\') return fail(line.number, "escape sequences are not supported");
      ++q;
    }
    if (q >= text_.size() || text_[q] != c || q >= line.end) return fail(line.number, "unterminated string");
    if (q + 1 < line.end) return fail(line.number, "unexpected text after the closing quote");
    n.kind = YamlKind::kScalar;
    n.quoted = true;
    n.text = text_.substr(pos + 1, q - pos - 1);
    advance(line);
    return true;
  }
  if (isItem(text_.substr(pos, line.end - pos)))
    return fail(line.number, "a sequence item must start its line");
  const std::string_view scalar = text_.substr(pos, line.end - pos);
  for (std::size_t i = 0; i < scalar.size(); ++i) {
    if (scalar[i] == ':' && (i + 1 == scalar.size() || isSpace(scalar[i + 1]))) {
      return fail(line.number, in_sequence ? "mappings inside sequences are not supported"
                                           : "a second ':' on the line (one 'key: value' per line)");
    }
  }
  n.kind = YamlKind::kScalar;
  n.text = scalar;
  advance(line);
  return true;
}

bool YamlParser::parseBlockSequence(int node, int indent, int depth) {
  if (depth >= YamlDocument::kMaxDepth) return fail(line_no_, "sequences nested too deeply");
  YamlNode& seq = doc_->nodes_[node];
  seq.kind = YamlKind::kSequence;
  seq.flow = false;
  int last = -1;
  int count = 0;
  Line l;
  while (true) {
    if (!peek(&l)) return false;
    if (l.eof || l.indent < indent) break;
    const std::string_view c = content(l);
    if (l.indent > indent) return fail(l.number, "unexpected indentation in a sequence");
    if (!isItem(c)) break;  // a key of the parent mapping at the same indentation
    const int item = newNode(node, &last, l.number);
    if (item < 0) return false;
    char index[16];
    std::snprintf(index, sizeof(index), "[%d]", count);
    const std::size_t saved = path_len_;
    if (path_len_ + std::strlen(index) < sizeof(path_)) {
      std::memcpy(path_ + path_len_, index, std::strlen(index) + 1);
      path_len_ += std::strlen(index);
    }
    std::size_t p = l.content + 1;
    while (p < l.end && isSpace(text_[p])) ++p;
    if (p >= l.end) return fail(l.number, "empty sequence item");
    if (!parseValue(item, l, p, indent, depth, true)) return false;
    popPath(saved);
    ++count;
  }
  doc_->nodes_[node].item_count = count;
  return true;
}

ReadError YamlDocument::parse(std::string_view text) {
  YamlParser parser(text, this);
  return parser.run();
}

}  // namespace fidpose
