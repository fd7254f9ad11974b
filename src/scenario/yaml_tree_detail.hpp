// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to the YAML reader, shared by yaml_tree.cpp (document, block and flow structure, public
// functions) and yaml_tree_scalars.cpp (scalars, keys, number and bool conversions): character classes,
// scalar decoding and the parser class. Not part of the scenario API; include
// scenario/yaml_tree.hpp instead.

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "scenario/yaml_tree.hpp"

namespace fidpose::scenario::yaml_detail {

/// "Not found" / "not on this line" index.
inline constexpr std::size_t kNpos = std::string_view::npos;
/// Longest key or text quoted in an error message, in bytes.
inline constexpr int kQuoteBytes = 60;
/// How keys may be written, for error messages.
inline constexpr const char* kKeyRule = "keys are words of letters, digits, '_', '.', '-', or quoted";

using Kind = YamlNode::Kind;

/// True for a space or a tab.
inline bool isSpace(char c) { return c == ' ' || c == '\t'; }
/// True for an ASCII decimal digit.
inline bool isDigit(char c) { return c >= '0' && c <= '9'; }
/// True for a character that may start a plain key: an ASCII letter or '_'.
inline bool isKeyStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
/// True for a character that may continue a plain key: a key start, a digit, '.' or '-'.
inline bool isKeyChar(char c) { return isKeyStart(c) || isDigit(c) || c == '.' || c == '-'; }
/// True for a flow indicator: ',' '[' ']' '{' '}'.
inline bool isFlowIndicator(char c) { return c == ',' || c == '[' || c == ']' || c == '{' || c == '}'; }
/// `n` capped at kQuoteBytes, as a printf precision.
inline int clip(std::size_t n) { return n > kQuoteBytes ? kQuoteBytes : static_cast<int>(n); }

/// True when s[i] is a separation after an indicator: a space, a tab or the end of the line.
inline bool sepAt(std::string_view s, std::size_t i) { return i >= s.size() || isSpace(s[i]); }
/// True when a comment starts at s[i]: '#' at the line start or after a space or tab.
inline bool commentAt(std::string_view s, std::size_t i) {
  return i < s.size() && s[i] == '#' && (i == 0 || isSpace(s[i - 1]));
}

/// True when a block sequence entry starts at s[i]: '-' then a space, a tab or the line end.
inline bool dashAt(std::string_view s, std::size_t i) {
  return i < s.size() && s[i] == '-' && sepAt(s, i + 1);
}

/// Sets the node's 1-based position from 0-based line index `li` and byte index `col`.
inline void place(YamlNode* node, std::size_t li, std::size_t col) {
  node->line = static_cast<int>(li) + 1;
  node->column = static_cast<int>(col) + 1;
}

/// Where and why decoding a scalar failed.
struct ScalarError {
  std::size_t col = 0;  ///< 0-based byte index into the line of the problem
  std::string message;  ///< what is wrong, without the position
};

/// Index just past the closing quote of the quoted scalar starting at s[i] (a '"' or '\''), or kNpos when
/// it does not end on this line. Does not check the escapes.
std::size_t quotedEnd(std::string_view s, std::size_t i);

/// Decodes the quoted scalar starting at s[col] (a '"' or '\'') into `*out` (UTF-8); `*end` is then just
/// past its closing quote. False with `*error` set on a bad escape or a missing closing quote.
bool decodeQuoted(std::string_view s, std::size_t col, std::string* out, std::size_t* end,
                  ScalarError* error);

/// End of the plain scalar starting at s[col] in block context: before a comment or the line end, trailing
/// spaces and tabs excluded.
std::size_t plainBlockEnd(std::string_view s, std::size_t col);

/// Index of the first ':' followed by a space, tab or the line end in s[col, end), or kNpos.
std::size_t plainColon(std::string_view s, std::size_t col, std::size_t end);

/// Where the plain scalar starting at s[col] in flow context stops: at a flow indicator, a comment, the
/// line end or a ':' followed by a space, tab, flow indicator or the line end. Trailing blanks included.
std::size_t plainFlowStop(std::string_view s, std::size_t col);

/// A position in the input, 0-based.
struct Pos {
  std::size_t line = 0;  // 0-based index into lines_
  std::size_t col = 0;   // 0-based byte index into the line
};

/// The recursive-descent parser behind parseYaml, one per input. Its members are defined in
/// yaml_tree.cpp (document, block and flow structure) and yaml_tree_scalars.cpp (scalars and keys).
class Parser {
 public:
  /// Parses `text` into `*root`; the first error found (or success).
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

}  // namespace fidpose::scenario::yaml_detail
