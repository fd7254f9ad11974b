// SPDX-License-Identifier: Apache-2.0
// The YAML reader's scalars and keys: quoted-scalar escapes, plain-scalar checks, the parser members that
// read a scalar, a key or a flow item, and the scalarTo* conversions declared in yaml_tree.hpp.
#include "scenario/yaml_tree.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <utility>

#include "scenario/yaml_tree_detail.hpp"

namespace fidpose::scenario {
namespace yaml_detail {
namespace {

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

bool scalarFail(std::size_t col, std::string message, ScalarError* error) {
  error->col = col;
  error->message = std::move(message);
  return false;
}

}  // namespace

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

bool decodeQuoted(std::string_view s, std::size_t col, std::string* out, std::size_t* end,
                  ScalarError* error) {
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
          if (d < 0) return scalarFail(i - 1, "'\\u' needs 4 hexadecimal digits", error);
          cp = cp * 16 + static_cast<unsigned>(d);
        }
        if (cp >= 0xD800 && cp <= 0xDFFF) {
          return scalarFail(i - 1,
                            "'\\u" + std::string(s.substr(i + 1, 4)) +
                                "' is a UTF-16 surrogate (write the character itself, in UTF-8)",
                            error);
        }
        if (cp == 0) return scalarFail(i - 1, "'\\u0000' (NUL) is not allowed", error);
        appendUtf8(cp, out);
        i += 4;
        break;
      }
      case '\0': return scalarFail(i - 1, "a '\\' at the line end (quoted strings end on their line)", error);
      default:
        return scalarFail(
            i - 1, std::string("unsupported escape '\\") + x + "' (supported: \\\" \\\\ \\/ \\n \\t \\uXXXX)",
            error);
    }
  }
  return scalarFail(col,
                    std::string("unterminated string: no closing ") + q +
                        " on this line (quoted strings end on their line)",
                    error);
}

std::size_t plainBlockEnd(std::string_view s, std::size_t col) {
  std::size_t end = col;
  while (end < s.size() && !commentAt(s, end)) ++end;
  while (end > col && isSpace(s[end - 1])) --end;
  return end;
}

std::size_t plainColon(std::string_view s, std::size_t col, std::size_t end) {
  for (std::size_t i = col; i < end; ++i) {
    if (s[i] == ':' && sepAt(s, i + 1)) return i;
  }
  return kNpos;
}

std::size_t plainFlowStop(std::string_view s, std::size_t col) {
  std::size_t end = col;
  while (end < s.size() && !isFlowIndicator(s[end]) && !commentAt(s, end) &&
         !(s[end] == ':' && (end + 1 >= s.size() || isSpace(s[end + 1]) || isFlowIndicator(s[end + 1])))) {
    ++end;
  }
  return end;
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
  const std::size_t end = yaml_detail::plainBlockEnd(s, col);
  const std::size_t i = yaml_detail::plainColon(s, col, end);
  if (i != kNpos && at_line_start) {
    return fail(li, i, "'%.*s' is not a key (%s) and a plain value may not hold ': '", clip(i - col),
                s.data() + col, kKeyRule);
  }
  if (i != kNpos) return fail(li, i, "a plain value may not hold ': ' (quote the value)");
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
  yaml_detail::ScalarError error;
  if (yaml_detail::decodeQuoted(lines_[li], col, out, end, &error)) return true;
  return fail(li, error.col, "%s", error.message.c_str());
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
  std::size_t end = yaml_detail::plainFlowStop(s, col);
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

}  // namespace yaml_detail

namespace {

using Kind = YamlNode::Kind;

// Checks the number grammar: [+-] digits [. digits] [e [+-] digits], at least one digit before or after the
// point, no leading zeros; `integer` allows neither point nor exponent.
bool numberSyntax(std::string_view s, bool integer) {
  using yaml_detail::isDigit;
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
