// SPDX-License-Identifier: Apache-2.0
#include "scenario/yaml_tree.hpp"

#include <cstdarg>
#include <cstdio>
#include <unordered_map>
#include <utility>

#include "scenario/yaml_tree_detail.hpp"

namespace fidpose::scenario {
namespace yaml_detail {
namespace {

bool restBlank(std::string_view s, std::size_t i) {
  while (i < s.size() && isSpace(s[i])) ++i;
  return i >= s.size() || commentAt(s, i);
}
bool blankOrComment(std::string_view s) { return restBlank(s, 0); }
bool isDocMarker(std::string_view s) {
  return (s.substr(0, 3) == "---" || s.substr(0, 3) == "...") && sepAt(s, 3);
}

bool isBlockCollection(const YamlNode& node) { return (node.isMapping() || node.isSequence()) && !node.flow; }

}  // namespace

bool Parser::fail(std::size_t li, std::size_t col, const char* format, ...) {
  if (failed()) return false;
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  error_.line = static_cast<int>(li) + 1;
  error_.column = static_cast<int>(col) + 1;
  error_.message = buffer;
  return false;
}

bool Parser::checkDepth(std::size_t li, std::size_t col, int depth) {
  if (depth <= kYamlMaxDepth) return true;
  return fail(li, col, "nesting deeper than %d levels", kYamlMaxDepth);
}

bool Parser::addKey(std::unordered_map<std::string, int>* seen, const YamlEntry& entry) {
  const auto [it, inserted] = seen->emplace(entry.key, entry.line);
  if (inserted) return true;
  return fail(static_cast<std::size_t>(entry.line - 1), static_cast<std::size_t>(entry.column - 1),
              "duplicate key '%.*s' (first on line %d)", clip(entry.key.size()), entry.key.data(),
              it->second);
}

bool Parser::splitLines(std::string_view text) {
  std::size_t start = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  for (std::size_t i = start; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      std::size_t end = i;
      if (end > start && text[end - 1] == '\r') --end;
      lines_.push_back(text.substr(start, end - start));
      start = i + 1;
    } else if ((c < 0x20 && c != '\t' && !(c == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) ||
               c == 0x7F) {
      return fail(lines_.size(), i - start, "control character 0x%02x", c);
    }
  }
  lines_.push_back(text.substr(start));
  return true;
}

bool Parser::readHeader() {
  std::size_t directive_line = kNpos;
  for (next_ = 0; next_ < lines_.size(); ++next_) {
    const std::string_view s = lines_[next_];
    if (blankOrComment(s)) continue;
    if (s[0] == '%') {
      if (s.substr(0, 5) != "%YAML" || !(s.size() == 5 || s[5] == ' ' || s[5] == ':')) {
        const std::size_t n = std::min(s.find(' '), s.size());
        return fail(next_, 0, "directive '%.*s' is not supported (only %%YAML)", clip(n), s.data());
      }
      if (directive_line != kNpos) return fail(next_, 0, "a second %%YAML directive");
      std::size_t v = 5;
      while (v < s.size() && (s[v] == ' ' || s[v] == ':')) ++v;
      if (s.substr(v, 2) != "1." || !isDigit(v + 2 < s.size() ? s[v + 2] : ' ')) {
        return fail(next_, v, "unsupported YAML version (1.x expected)");
      }
      directive_line = next_;
      continue;
    }
    if (s.substr(0, 3) == "---" && isDocMarker(s)) {
      if (!restBlank(s, 3)) {
        return fail(next_, 4, "nothing may follow '---' on its line (start the document on the next line)");
      }
      ++next_;
      return true;
    }
    break;
  }
  if (directive_line != kNpos) return fail(directive_line, 0, "a %%YAML directive must be followed by '---'");
  return true;
}

bool Parser::readTrailer() {
  if (next_ >= lines_.size()) return true;
  if (lines_[next_][0] == '-') {
    return fail(next_, 0, "a second document is not supported (one document per file)");
  }
  if (!restBlank(lines_[next_], 3)) return fail(next_, 4, "nothing may follow '...' on its line");
  for (std::size_t li = next_ + 1; li < lines_.size(); ++li) {
    const std::string_view s = lines_[li];
    if (blankOrComment(s)) continue;
    if (s[0] == '%' || (isDocMarker(s) && s[0] == '-')) {
      return fail(li, 0, "a second document is not supported (one document per file)");
    }
    return fail(li, 0, "content after the document end marker '...' on line %zu", next_ + 1);
  }
  return true;
}

// Skips blank and comment lines. Returns the indentation of the next content line of the document (at
// next_), or -1 at the end of the input or at a '---' / '...' line (or on a tab in the indentation).
int Parser::nextIndent() {
  for (; next_ < lines_.size(); ++next_) {
    const std::string_view s = lines_[next_];
    if (blankOrComment(s)) continue;
    if (isDocMarker(s)) return -1;
    std::size_t n = 0;
    while (s[n] == ' ') ++n;
    if (s[n] == '\t') {
      fail(next_, n, "tab in indentation (indent with spaces)");
      return -1;
    }
    return static_cast<int>(n);
  }
  return -1;
}

YamlError Parser::run(std::string_view text, YamlNode* root) {
  if (!splitLines(text) || !readHeader()) return error_;
  int m = nextIndent();
  if (m >= 0) {
    if (!parseBlock(next_, static_cast<std::size_t>(m), 1, root)) return error_;
    const int root_indent = m;
    m = nextIndent();
    if (m >= 0 && (root->kind == Kind::kScalar || root->flow)) {
      fail(next_, static_cast<std::size_t>(m), "more content after the document's single value");
    } else if (m >= 0) {
      fail(next_, static_cast<std::size_t>(m),
           "indentation %d is less than that of the document's first line (%d)", m, root_indent);
    }
  }
  if (!failed()) readTrailer();
  return error_;
}

// A block node whose first character is at (li, col): a sequence, a mapping, or a value on one line.
bool Parser::parseBlock(std::size_t li, std::size_t col, int depth, YamlNode* out) {
  const std::string_view s = lines_[li];
  if (dashAt(s, col)) return parseSequence(li, col, depth, false, out);
  std::size_t e = kNpos;
  if (s[col] == '"' || s[col] == '\'') {
    e = quotedEnd(s, col);
  } else if (isKeyStart(s[col])) {
    for (e = col + 1; e < s.size() && isKeyChar(s[e]);) ++e;
  }
  if (e != kNpos && e < s.size() && s[e] == ':' && sepAt(s, e + 1)) return parseMapping(li, col, depth, out);
  return parseValueOnLine(li, col, depth, true, out);
}

// The value of a key or dash with nothing after it on line li: a block node on the next lines indented
// deeper than `indent`, a sequence at `indent` itself when `sequence_at_indent`, or null (placed at col).
bool Parser::parseBelow(std::size_t li, std::size_t col, int indent, int depth, bool sequence_at_indent,
                        YamlNode* out) {
  next_ = li + 1;
  const int m = nextIndent();
  if (failed()) return false;
  const auto mc = static_cast<std::size_t>(m);
  if (m > indent) return parseBlock(next_, mc, depth, out);
  if (m == indent && sequence_at_indent && dashAt(lines_[next_], mc)) {
    return parseSequence(next_, mc, depth, true, out);
  }
  place(out, li, col);
  return true;
}

// After an element of the block collection `block` (elements indented by `indent`): *m is the indentation
// of the next line (< indent: the collection ends; == indent: the next element). `nested` tells whether the
// element's value was a block collection, `what` names it for errors.
bool Parser::nextInBlock(const YamlNode& block, int indent, bool nested, const std::string& what, int* m) {
  *m = nextIndent();
  if (failed()) return false;
  if (*m <= indent) return true;
  const auto mc = static_cast<std::size_t>(*m);
  if (!nested) {
    return fail(next_, mc, "deeper indentation after %s (a value does not continue on the next line)",
                what.c_str());
  }
  return fail(next_, mc, "indentation %d matches no enclosing block (the %s at line %d are indented by %d)",
              *m, block.isMapping() ? "keys of the mapping" : "entries of the sequence", block.line, indent);
}

bool Parser::parseMapping(std::size_t li, std::size_t col, int depth, YamlNode* out) {
  if (!checkDepth(li, col, depth)) return false;
  out->kind = Kind::kMapping;
  place(out, li, col);
  const int indent = static_cast<int>(col);
  std::unordered_map<std::string, int> seen;
  for (;;) {
    YamlEntry entry;
    std::size_t after = 0;
    if (!readKey(li, col, false, &entry, &after) || !addKey(&seen, entry)) return false;
    const std::string_view s = lines_[li];
    std::size_t v = after;
    while (v < s.size() && isSpace(s[v])) ++v;
    const bool ok = v < s.size() && !commentAt(s, v)
                        ? parseValueOnLine(li, v, depth + 1, false, &entry.value)
                        : parseBelow(li, after, indent, depth + 1, true, &entry.value);
    if (!ok) return false;
    const bool nested = isBlockCollection(entry.value);
    const std::string what = "the value of key '" + entry.key.substr(0, kQuoteBytes) + "'";
    out->entries.push_back(std::move(entry));
    int m = 0;
    if (!nextInBlock(*out, indent, nested, what, &m)) return false;
    if (m < indent) return true;
    col = static_cast<std::size_t>(m);
    li = next_;
    if (dashAt(lines_[li], col)) {
      return fail(li, col, "a sequence entry '- ' where a key of the mapping at line %d was expected",
                  out->line);
    }
  }
}

bool Parser::parseSequence(std::size_t li, std::size_t col, int depth, bool under_key, YamlNode* out) {
  if (!checkDepth(li, col, depth)) return false;
  out->kind = Kind::kSequence;
  place(out, li, col);
  const int indent = static_cast<int>(col);
  for (;;) {
    const std::string_view s = lines_[li];
    std::size_t v = col + 1;
    while (v < s.size() && s[v] == ' ') ++v;
    if (v < s.size() && s[v] == '\t') return fail(li, v, "tab after '-' (use spaces)");
    YamlNode item;
    const bool ok = v < s.size() && !commentAt(s, v)
                        ? parseBlock(li, v, depth + 1, &item)
                        : parseBelow(li, col + 1, indent, depth + 1, false, &item);
    if (!ok) return false;
    const bool nested = isBlockCollection(item);
    out->items.push_back(std::move(item));
    int m = 0;
    if (!nextInBlock(*out, indent, nested, "the sequence entry at line " + std::to_string(li + 1), &m)) {
      return false;
    }
    if (m < indent) return true;
    col = static_cast<std::size_t>(m);
    li = next_;
    if (!dashAt(lines_[li], col)) {
      if (under_key) return true;
      return fail(li, col, "expected a sequence entry '- ' like the one at line %d (or less indentation)",
                  out->line);
    }
  }
}

// Steps over spaces, tabs, comments and line ends inside a flow collection opened at `open`.
bool Parser::skipFlowSpace(Pos open) {
  for (;;) {
    const std::string_view s = lines_[at_.line];
    while (at_.col < s.size() && isSpace(s[at_.col])) ++at_.col;
    if (at_.col < s.size() && !commentAt(s, at_.col)) return true;
    ++at_.line;
    at_.col = 0;
    const char c = lines_[open.line][open.col];
    if (at_.line >= lines_.size()) return fail(open.line, open.col, "'%c' is not closed (end of input)", c);
    if (isDocMarker(lines_[at_.line])) {
      return fail(open.line, open.col, "'%c' is not closed before the document marker on line %zu", c,
                  at_.line + 1);
    }
  }
}

// The flow collection at at_ ('[' or '{'); at_ is then just past its closing bracket.
bool Parser::parseFlow(int depth, YamlNode* out) {
  if (!checkDepth(at_.line, at_.col, depth)) return false;
  const Pos open = at_;
  const bool sequence = cur() == '[';
  const char close = sequence ? ']' : '}';
  out->kind = sequence ? Kind::kSequence : Kind::kMapping;
  out->flow = true;
  place(out, at_.line, at_.col);
  std::unordered_map<std::string, int> seen;
  ++at_.col;
  for (;;) {
    if (!skipFlowSpace(open)) return false;
    if (cur() == close) break;
    if (cur() == ',') {
      return fail(at_.line, at_.col, sequence ? "empty item before ','" : "missing key before ','");
    }
    if (sequence) {
      YamlNode item;
      if (!parseFlowNode(depth + 1, true, &item)) return false;
      out->items.push_back(std::move(item));
    } else {
      YamlEntry entry;
      if (!readKey(at_.line, at_.col, true, &entry, &at_.col) || !addKey(&seen, entry)) return false;
      const Pos after = at_;
      if (!skipFlowSpace(open)) return false;
      if (cur() == ',' || cur() == '}') {
        place(&entry.value, after.line, after.col);
      } else if (!parseFlowNode(depth + 1, false, &entry.value)) {
        return false;
      }
      out->entries.push_back(std::move(entry));
    }
    if (!skipFlowSpace(open)) return false;
    const char c = cur();
    if (c == ',') {
      ++at_.col;
      continue;
    }
    if (c == close) break;
    if (sequence && c == ':') {
      return fail(at_.line, at_.col, "'key: value' inside '[...]' is not supported (write {key: value})");
    }
    return fail(
        at_.line, at_.col,
        "expected ',' or '%c' after the %s, found '%c' (the '%c' at line %zu, column %zu is still open)",
        close, sequence ? "item" : "value", c, sequence ? '[' : '{', open.line + 1, open.col + 1);
  }
  ++at_.col;
  return true;
}

}  // namespace yaml_detail

const YamlNode* YamlNode::find(std::string_view key) const {
  for (const YamlEntry& entry : entries) {
    if (entry.key == key) return &entry.value;
  }
  return nullptr;
}

std::string YamlError::toString() const {
  if (ok()) return "ok";
  if (line <= 0) return message;
  return "line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + message;
}

YamlError parseYaml(std::string_view text, YamlNode* root) {
  if (text.size() > kYamlMaxInputBytes) {
    YamlError error;
    error.message = "input of " + std::to_string(text.size()) + " bytes is larger than the limit of " +
                    std::to_string(kYamlMaxInputBytes) + " bytes";
    return error;
  }
  YamlNode tree;
  yaml_detail::Parser parser;
  YamlError error = parser.run(text, &tree);
  if (error.ok() && root != nullptr) *root = std::move(tree);
  return error;
}

const char* yamlKindName(YamlNode::Kind kind) {
  using Kind = YamlNode::Kind;
  switch (kind) {
    case Kind::kNull: return "null";
    case Kind::kScalar: return "scalar";
    case Kind::kSequence: return "sequence";
    case Kind::kMapping: return "mapping";
  }
  return "?";
}

}  // namespace fidpose::scenario
