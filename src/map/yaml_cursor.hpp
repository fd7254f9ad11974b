// SPDX-License-Identifier: Apache-2.0
#pragma once

// The lexical layer of the marker map reader: a cursor over a strict YAML subset (block mappings and
// sequences by indentation, flow sequences and mappings that may span lines, plain and double-quoted
// scalars, comments). It knows nothing of the map schema. Internal to the map module.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "map/map_yaml.hpp"

namespace fidpose::map_yaml {

/// A scalar as written: the text of a plain scalar (trimmed) or the inside of a double-quoted one
/// (escapes not yet decoded), and the line it starts on.
struct Token {
  std::string_view text;
  int line = 0;
  bool quoted = false;
};

/// The numbers of a flow sequence of numbers, flat ([a, b, c]) or one level nested ([[a, b], [c, d]]).
struct NumberList {
  static constexpr int kMaxValues = 36;
  double values[kMaxValues] = {};
  int count = 0;        ///< numbers read, row after row
  int rows = 0;         ///< nested rows (0 when flat)
  bool ragged = false;  ///< nested rows of different lengths, or numbers mixed with rows
  int line = 0;         ///< line of the opening bracket
};

/// Reads the text front to back and records the first error in a MapParseError. Every reading function
/// returns false once an error is recorded.
class Cursor {
 public:
  Cursor(std::string_view text, MapParseError* error) : text_(text), error_(error) {}

  /// A saved position (for looking ahead).
  struct Mark {
    std::size_t pos;
    int line;
  };
  [[nodiscard]] Mark mark() const { return {pos_, line_}; }
  void reset(Mark m) {
    pos_ = m.pos;
    line_ = m.line;
  }

  [[nodiscard]] bool atEnd() const { return pos_ >= text_.size(); }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] char peek(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }

  /// Steps over `n` characters of the current line (which the caller has looked at).
  void skipChars(std::size_t n) { pos_ += n; }
  /// Skips lines that are empty, blank or hold only a comment; the cursor is then at the start of a
  /// content line or at the end.
  void skipBlankLines();
  /// At the start of a line: consumes the leading spaces and stores their count. False (error) on a tab.
  bool readIndent(int* columns);
  /// True when the cursor is at a block sequence entry: '-' followed by a space or the end of the line.
  [[nodiscard]] bool atDash() const;
  /// Consumes "- " (and further spaces) of a sequence entry; stores the column of what follows.
  void consumeDash(int indent, int* content_column);
  /// Reads a key (letters, digits, '_', not starting with a digit) and the ':' after it, which must be
  /// followed by a space or the end of the line.
  bool readKey(std::string_view* key);
  /// Reads a plain or double-quoted scalar. A plain one ends at the end of the line or a comment, and in
  /// flow context also at ',', ']' or '}'. An empty scalar is allowed (text empty, not quoted).
  bool readScalar(Token* token, bool flow, const char* field);
  /// Reads a flow sequence of numbers at the cursor ('[' ... ']', newlines and comments allowed inside).
  bool readNumberList(NumberList* list, const char* field);
  /// Spaces and tabs within the line.
  void skipSpaces();
  /// Spaces, tabs, newlines and comments (inside flow collections).
  void skipFlowSpace();
  /// The rest of the line must be blank or a comment; consumes it and the newline.
  bool endOfLine(const char* field);

  /// A number (decimal, optional sign and exponent; finite) from a scalar token.
  bool parseNumber(const Token& token, const char* field, double* value);
  /// A decimal integer from a scalar token.
  bool parseInteger(const Token& token, const char* field, std::int64_t* value);
  /// Decodes a scalar into `out` (escapes \" and \\ of quoted ones); at most `capacity` bytes.
  bool decodeString(const Token& token, const char* field, char* out, std::size_t capacity,
                    std::size_t* length);

  /// Sets the marker index that errors name (-1 outside the marker list).
  void setMarker(int index) { marker_ = index; }
  /// Records an error (unless one is recorded already) and returns false.
  bool fail(StatusCode code, int line, const char* field, const char* format, ...)
      __attribute__((format(printf, 5, 6)));
  [[nodiscard]] bool failed() const { return !error_->ok(); }

 private:
  bool atComment() const;
  void nextLine();

  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int marker_ = -1;
  MapParseError* error_;
};

}  // namespace fidpose::map_yaml
