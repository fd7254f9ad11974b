#include "scenario/yaml_tree.hpp"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <system_error>
#include <unordered_map>
#include <utility>

namespace fidpose::scenario {
namespace {

using Kind = YamlNode::Kind;
constexpr std::size_t kNpos = std::string_view::npos;
constexpr int kQuoteBytes = 60;  // longest key or text quoted in an error message
constexpr const char* kKeyRule = "keys are words of letters, digits, '_', '.', '-', or quoted";

bool isSpace(char c) { return c == ' ' || c == '\t'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isKeyStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool isKeyChar(char c) { return isKeyStart(c) || isDigit(c) || c == '.' || c == '-'; }
bool isFlowIndicator(char c) { return c == ',' || c == '[' || c == ']' || c == '{' || c == '}'; }
int clip(std::size_t n) { return n > kQuoteBytes ? kQuoteBytes : static_cast<int>(n); }

// Separation after an indicator: a space, a tab or the end of the line.
bool sepAt(std::string_view s, std::size_t i) { return i >= s.size() || isSpace(s[i]); }
// A comment starts with '#' at the line start or after a space or tab.
bool commentAt(std::string_view s, std::size_t i) {
  return i < s.size() && s[i] == '#' && (i == 0 || isSpace(s[i - 1]));
}
bool restBlank(std::string_view s, std::size_t i) {
  while (i < s.size() && isSpace(s[i])) ++i;
  return i >= s.size() || commentAt(s, i);
}
bool blankOrComment(std::string_view s) { return restBlank(s, 0); }
bool dashAt(std::string_view s, std::size_t i) { return i < s.size() && s[i] == '-' && sepAt(s, i + 1); }
bool isDocMarker(std::string_view s) {
  return (s.substr(0, 3) == "---" || s.substr(0, 3) == "...") && sepAt(s, 3);
}

// Index just past the closing quote of the quoted scalar starting at s[i], or kNpos (not on this line).
std::size_t quotedEnd(std::string_view s, std::size_t i) {
  const char q = s[i];
  for (std::size_t j = i + 1; j < s.size(); ++j) {
    if (q == '"' && s[j] == '\\') {
      ++j;
    } else if (s[j] == q) {
      if (q == '\'' && j + 1 < s.size() && s[j + 1] == '\'') {
        ++j;
      } else {
        return j + 1;
      }
    }
  }
  return kNpos;
}

void appendUtf8(unsigned cp, std::string* out) {
  if (cp < 0x80) {
    out->push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

void place(YamlNode* node, std::size_t li, std::size_t col) {
  node->line = static_cast<int>(li) + 1;
  node->column = static_cast<int>(col) + 1;
}
bool isBlockCollection(const YamlNode& node) { return (node.isMapping() || node.isSequence()) && !node.flow; }

struct Pos {
  std::size_t line = 0;  // 0-based index into lines_
  std::size_t col = 0;   // 0-based byte index into the line
};

class Parser {
 public:
  YamlError run(std::string_view text, YamlNode* root);

 private:
  bool splitLines(std::string_view text);
  bool readHeader();
  bool readTrailer();
  int nextIndent();
  bool parseBlock(std::size_t li, std::size_t col, int depth, YamlNode* out);
  bool parseMapping(std::size_t li, std::size_t col, int depth, YamlNode* out);
  bool parseSequence(std::size_t li, std::size_t col, int depth, bool under_key, YamlNode* out);
  bool parseValueOnLine(std::size_t li, std::size_t col, int depth, bool at_line_start, YamlNode* out);
  bool parseBelow(std::size_t li, std::size_t col, int indent, int depth, bool sequence_at_indent,
                  YamlNode* out);
  bool nextInBlock(const YamlNode& block, int indent, bool nested, const std::string& what, int* m);
  bool readKey(std::size_t li, std::size_t col, bool flow, YamlEntry* entry, std::size_t* after);
  bool readQuoted(std::size_t li, std::size_t col, std::string* out, std::size_t* end);
  bool endOfLine(std::size_t li, std::size_t col);
  bool refusedStart(std::size_t li, std::size_t col);
  bool parseFlow(int depth, YamlNode* out);
  bool parseFlowNode(int depth, bool in_sequence, YamlNode* out);
  bool skipFlowSpace(Pos open);
  bool checkDepth(std::size_t li, std::size_t col, int depth);
  bool addKey(std::unordered_map<std::string, int>* seen, const YamlEntry& entry);
  [[nodiscard]] char cur() const {
    const std::string_view s = lines_[at_.line];
    return at_.col < s.size() ? s[at_.col] : '\0';
  }
  bool fail(std::size_t li, std::size_t col, const char* format, ...) __attribute__((format(printf, 4, 5)));
  [[nodiscard]] bool failed() const { return !error_.ok(); }

  std::vector<std::string_view> lines_;
  std::size_t next_ = 0;  // block context: the next line not yet read
  Pos at_;                // flow context: the cursor
  YamlError error_;
};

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

// Refuses what may not start a value (anchors, aliases, tags, block scalars, ...); false after an error.
bool Parser::refusedStart(std::size_t li, std::size_t col) {
  const std::string_view s = lines_[li];
  switch (s[col]) {
    case '&': return fail(li, col, "anchors ('&') are not supported");
    case '*': return fail(li, col, "aliases ('*') are not supported");
    case '!': return fail(li, col, "tags ('!') are not supported");
    case '|':
    case '>': return fail(li, col, "block scalars ('|' and '>') are not supported (use a quoted string)");
    case '@':
    case '`':
    case '%': return fail(li, col, "'%c' may not start a plain value (quote the value)", s[col]);
    case '?':
      if (sepAt(s, col + 1)) return fail(li, col, "complex keys ('?') are not supported");
      return fail(li, col, "'?' may not start a plain value (quote the value)");
    case '#':
      return fail(li, col, "'#' starts a comment only after a space (quote a value starting with '#')");
    case ']':
    case '}':
    case ',': return fail(li, col, "unexpected '%c'", s[col]);
    default: return true;
  }
}

// A scalar or flow collection starting at (li, col) in block context; the rest of its (last) line must be
// blank or a comment. next_ is then the line after it.
bool Parser::parseValueOnLine(std::size_t li, std::size_t col, int depth, bool at_line_start, YamlNode* out) {
  const std::string_view s = lines_[li];
  const char c = s[col];
  if (c == '[' || c == '{') {
    at_ = {li, col};
    return parseFlow(depth, out) && endOfLine(at_.line, at_.col);
  }
  if (!refusedStart(li, col)) return false;
  if (dashAt(s, col)) {
    return fail(li, col, "a block sequence may not start on the line of its key (put '- ' on the next line)");
  }
  out->kind = Kind::kScalar;
  place(out, li, col);
  if (c == '"' || c == '\'') {
    std::size_t end = 0;
    out->quoted = true;
    return readQuoted(li, col, &out->text, &end) && endOfLine(li, end);
  }
  std::size_t end = col;
  while (end < s.size() && !commentAt(s, end)) ++end;
  while (end > col && isSpace(s[end - 1])) --end;
  for (std::size_t i = col; i < end; ++i) {
    if (s[i] != ':' || !sepAt(s, i + 1)) continue;
    if (at_line_start) {
      return fail(li, i, "'%.*s' is not a key (%s) and a plain value may not hold ': '", clip(i - col),
                  s.data() + col, kKeyRule);
    }
    return fail(li, i, "a plain value may not hold ': ' (quote the value)");
  }
  out->text.assign(s.substr(col, end - col));
  next_ = li + 1;
  return true;
}

bool Parser::endOfLine(std::size_t li, std::size_t col) {
  const std::string_view s = lines_[li];
  while (col < s.size() && isSpace(s[col])) ++col;
  if (col < s.size() && !commentAt(s, col)) {
    return fail(li, col, "unexpected text after the value: '%.*s'", clip(s.size() - col), s.data() + col);
  }
  next_ = li + 1;
  return true;
}

// A key at (li, col) and its ':'; *after is the index just past the ':', which must be followed by a space
// or the line end; in flow context also by ',' or '}', and after a quoted key by anything (as in JSON).
bool Parser::readKey(std::size_t li, std::size_t col, bool flow, YamlEntry* entry, std::size_t* after) {
  const std::string_view s = lines_[li];
  entry->line = static_cast<int>(li) + 1;
  entry->column = static_cast<int>(col) + 1;
  std::size_t e = col;
  if (s[col] == '"' || s[col] == '\'') {
    if (!readQuoted(li, col, &entry->key, &e)) return false;
    entry->key_quoted = true;
  } else if (isKeyStart(s[col])) {
    while (e < s.size() && isKeyChar(s[e])) ++e;
    entry->key.assign(s.substr(col, e - col));
  } else {
    if (s[col] == '[' || s[col] == '{') return fail(li, col, "flow collections as keys are not supported");
    if (!refusedStart(li, col)) return false;
    return fail(li, col, "expected a key (%s), found '%.*s'", kKeyRule, clip(s.size() - col), s.data() + col);
  }
  if (e >= s.size() || s[e] != ':') {
    return fail(li, e, "expected ':' after key '%.*s' (%s)", clip(entry->key.size()), entry->key.data(),
                kKeyRule);
  }
  const char n = e + 1 < s.size() ? s[e + 1] : ' ';
  if (!isSpace(n) && !(flow && (entry->key_quoted || n == ',' || n == '}'))) {
    return fail(li, e + 1, "':' after a key must be followed by a space or the line end");
  }
  *after = e + 1;
  return true;
}

// Decodes the quoted scalar starting at (li, col); *end is just past its closing quote.
bool Parser::readQuoted(std::size_t li, std::size_t col, std::string* out, std::size_t* end) {
  const std::string_view s = lines_[li];
  const char q = s[col];
  out->clear();
  for (std::size_t i = col + 1; i < s.size(); ++i) {
    const char c = s[i];
    if (c == q) {
      if (q == '\'' && i + 1 < s.size() && s[i + 1] == '\'') {
        out->push_back('\'');
        ++i;
        continue;
      }
      *end = i + 1;
      return true;
    }
    if (c != '\\' || q == '\'') {
      out->push_back(c);
      continue;
    }
    const char x = i + 1 < s.size() ? s[i + 1] : '\0';
    ++i;
    switch (x) {
      case '"':
      case '\\':
      case '/': out->push_back(x); break;
      case 'n': out->push_back('\n'); break;
      case 't': out->push_back('\t'); break;
      case 'u': {
        unsigned cp = 0;
        for (std::size_t k = 1; k <= 4; ++k) {
          const char h = i + k < s.size() ? s[i + k] : '\0';
          const int d = isDigit(h)               ? h - '0'
                        : (h >= 'a' && h <= 'f') ? h - 'a' + 10
                        : (h >= 'A' && h <= 'F') ? h - 'A' + 10
                                                 : -1;
          if (d < 0) return fail(li, i - 1, "'\\u' needs 4 hexadecimal digits");
          cp = cp * 16 + static_cast<unsigned>(d);
        }
        if (cp >= 0xD800 && cp <= 0xDFFF) {
          return fail(li, i - 1, "'\\u%.4s' is a UTF-16 surrogate (write the character itself, in UTF-8)",
                      s.data() + i + 1);
        }
        if (cp == 0) return fail(li, i - 1, "'\\u0000' (NUL) is not allowed");
        appendUtf8(cp, out);
        i += 4;
        break;
      }
      case '\0': return fail(li, i - 1, "a '\\' at the line end (quoted strings end on their line)");
      default:
        return fail(li, i - 1, "unsupported escape '\\%c' (supported: \\\" \\\\ \\/ \\n \\t \\uXXXX)", x);
    }
  }
  return fail(li, col, "unterminated string: no closing %c on this line (quoted strings end on their line)",
              q);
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

bool Parser::parseFlowNode(int depth, bool in_sequence, YamlNode* out) {
  const std::string_view s = lines_[at_.line];
  const std::size_t col = at_.col;
  const char c = s[col];
  if (c == '[' || c == '{') return parseFlow(depth, out);
  if (!refusedStart(at_.line, col)) return false;
  if (c == '-' && (col + 1 >= s.size() || isSpace(s[col + 1]) || isFlowIndicator(s[col + 1]))) {
    return fail(at_.line, col, "block sequence entries ('- ') are not allowed inside '[...]' or '{...}'");
  }
  out->kind = Kind::kScalar;
  place(out, at_.line, col);
  if (c == '"' || c == '\'') {
    out->quoted = true;
    return readQuoted(at_.line, col, &out->text, &at_.col);
  }
  if (c == ':')
    return fail(at_.line, col, "a plain value inside '[...]' or '{...}' may not start with ':' (quote it)");
  std::size_t end = col;
  while (end < s.size() && !isFlowIndicator(s[end]) && !commentAt(s, end) &&
         !(s[end] == ':' && (end + 1 >= s.size() || isSpace(s[end + 1]) || isFlowIndicator(s[end + 1])))) {
    ++end;
  }
  if (end < s.size() && s[end] == ':') {
    if (in_sequence) {
      return fail(at_.line, end, "'key: value' inside '[...]' is not supported (write {key: value})");
    }
    return fail(at_.line, end, "a plain value may not hold ': ' (quote the value)");
  }
  at_.col = end;
  while (end > col && isSpace(s[end - 1])) --end;
  out->text.assign(s.substr(col, end - col));
  return true;
}

}  // namespace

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
  Parser parser;
  YamlError error = parser.run(text, &tree);
  if (error.ok() && root != nullptr) *root = std::move(tree);
  return error;
}

const char* yamlKindName(YamlNode::Kind kind) {
  switch (kind) {
    case Kind::kNull: return "null";
    case Kind::kScalar: return "scalar";
    case Kind::kSequence: return "sequence";
    case Kind::kMapping: return "mapping";
  }
  return "?";
}

namespace {

// Checks the number grammar: [+-] digits [. digits] [e [+-] digits], at least one digit before or after the
// point, no leading zeros; `integer` allows neither point nor exponent.
bool numberSyntax(std::string_view s, bool integer) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t int_start = i;
  while (i < s.size() && isDigit(s[i])) ++i;
  const std::size_t int_digits = i - int_start;
  if (int_digits > 1 && s[int_start] == '0') return false;
  if (integer) return int_digits > 0 && i == s.size();
  std::size_t frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    for (++i; i < s.size() && isDigit(s[i]); ++i) ++frac_digits;
  }
  if (int_digits + frac_digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    const std::size_t exp_start = i;
    while (i < s.size() && isDigit(s[i])) ++i;
    if (i == exp_start) return false;
  }
  return i == s.size();
}

}  // namespace

bool scalarToDouble(const YamlNode& node, double* value) {
  if (node.kind != Kind::kScalar || node.quoted || !numberSyntax(node.text, false)) return false;
  const std::string_view s = node.text;
  const std::size_t skip = s[0] == '+' ? 1 : 0;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool scalarToInt(const YamlNode& node, std::int64_t* value) {
  if (node.kind != Kind::kScalar || node.quoted || !numberSyntax(node.text, true)) return false;
  const std::string_view s = node.text;
  const std::size_t skip = s[0] == '+' ? 1 : 0;
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return false;
  *value = v;
  return true;
}

bool scalarToBool(const YamlNode& node, bool* value) {
  if (node.kind != Kind::kScalar || node.quoted) return false;
  if (node.text == "true" || node.text == "false") {
    *value = node.text == "true";
    return true;
  }
  return false;
}

}  // namespace fidpose::scenario
