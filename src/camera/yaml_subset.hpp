// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "camera/read_error.hpp"

namespace fidpose {

/// What a YAML node holds.
enum class YamlKind : std::uint8_t {
  kNull,      ///< a key with no value
  kScalar,    ///< a plain or quoted scalar (text)
  kMapping,   ///< block mapping: its entries are children
  kSequence,  ///< flow sequence `[a, b]` (items read with YamlSequenceReader) or block sequence (`- a` lines)
};

/// One node of a YamlDocument. Views point into the parsed text, which must outlive the document.
struct YamlNode {
  YamlKind kind = YamlKind::kNull;  ///< what the node holds
  bool quoted = false;              ///< a scalar written in quotes (a string, never a number)
  bool flow = false;                ///< a sequence written as `[ ... ]`
  std::string_view key;             ///< key of a mapping entry; empty for the root and sequence items
  std::string_view tag;             ///< the tag after "!!" (e.g. "opencv-matrix"); empty when none
  std::string_view text;            ///< scalar: its text without quotes; flow sequence: its source `[ ... ]`
  int line = 0;                     ///< 1-based line of the key (entries) or of the item (sequence items)
  int value_line = 0;               ///< 1-based line where the value starts
  int item_count = 0;               ///< sequence: number of items
  int first_child = -1;             ///< mapping entries or block-sequence items: index of the first, -1 none
  int next_sibling = -1;            ///< index of the next entry or item of the same parent, -1 none
};

/// One item of a sequence, as read by YamlSequenceReader or YamlFlowCursor.
struct YamlItem {
  std::string_view text;  ///< scalar text without quotes, or the source of a nested `[ ... ]`
  int line = 0;           ///< 1-based line of the item
  bool quoted = false;    ///< written in quotes
  bool nested = false;    ///< a nested flow sequence (its items are not read)
};

/// Reads the items of one flow sequence `[ a, "b", [c, d], ]` that may span lines and hold comments.
/// Strict: items are separated by commas (one trailing comma allowed), plain scalars may not hold flow
/// indicators, quoted scalars end on their line, flow mappings `{}` are refused. Allocation-free.
class YamlFlowCursor {
 public:
  /// The outcome of next().
  enum class Step : std::uint8_t { kItem, kEnd, kError };

  /// A cursor over `text`, which starts with '[' on line `line`; `field` (zero-terminated, static or
  /// outliving the cursor) names the sequence in error messages; `depth` is the nesting level.
  YamlFlowCursor(std::string_view text, int line, const char* field, int depth = 0);

  /// The next item (kItem), the closing bracket (kEnd), or a syntax error (kError, `error` set).
  Step next(YamlItem* item, ReadError* error);

  /// After kEnd: the number of bytes from '[' through the matching ']'.
  [[nodiscard]] std::size_t consumed() const { return pos_; }
  /// The line the cursor is on (after kEnd: the line of the closing ']').
  [[nodiscard]] int line() const { return line_; }

  static constexpr int kMaxDepth = 8;  ///< deepest nesting of flow sequences accepted

 private:
  bool skipSpace(ReadError* error);

  std::string_view text_;
  std::size_t pos_ = 1;
  int line_ = 0;
  int open_line_ = 0;
  const char* field_ = "";
  int depth_ = 0;
  bool expect_item_ = true;
  bool done_ = false;
};

/// A parsed document of the YAML subset that camera calibration files use (OpenCV FileStorage and ROS
/// camera_info): an optional `%YAML:1.0` / `%YAML 1.x` directive and `---`, one block mapping of
/// `key: value` lines nested by indentation (spaces only), values that are plain or quoted scalars
/// (no escapes), flow sequences, block sequences of scalars or flow sequences, `!!tag`s (e.g.
/// `!!opencv-matrix`) and `#` comments. Refused with an error naming line and key: tabs in indentation,
/// duplicate keys, flow mappings, block scalars, anchors and aliases, several documents, control characters.
/// Fixed capacity (kMaxNodes keys and block items; flow sequences of any length cost one node).
class YamlDocument {
 public:
  static constexpr int kMaxNodes = 256;  ///< keys and block-sequence items of one document
  static constexpr int kMaxDepth = 8;    ///< deepest nesting of mappings and sequences
  static constexpr int kMaxPath = 128;   ///< bytes of a key path in error messages

  /// Parses `text` (kept by view: it must outlive the document). On failure the document is empty and the
  /// error names the line and the key path ("camera_matrix.data: unterminated '['").
  ReadError parse(std::string_view text);

  /// The root mapping (valid after a successful parse).
  [[nodiscard]] const YamlNode& root() const { return nodes_[0]; }
  /// The entry `key` of `mapping`, or null.
  [[nodiscard]] const YamlNode* find(const YamlNode& mapping, std::string_view key) const;
  /// The first entry or block item of `node`, or null.
  [[nodiscard]] const YamlNode* firstChild(const YamlNode& node) const;
  /// The entry or block item after `node` in its parent, or null.
  [[nodiscard]] const YamlNode* nextSibling(const YamlNode& node) const;

 private:
  friend class YamlParser;
  YamlNode nodes_[kMaxNodes];
  int count_ = 0;
};

/// Reads the items of a sequence node of a YamlDocument, flow or block, in order. Allocation-free.
class YamlSequenceReader {
 public:
  /// A reader over `sequence` (a kSequence node of `document`).
  YamlSequenceReader(const YamlDocument& document, const YamlNode& sequence);
  /// The next item; false at the end.
  bool next(YamlItem* item);

 private:
  const YamlDocument& document_;
  const YamlNode* block_item_ = nullptr;
  YamlFlowCursor flow_;
  bool is_flow_ = false;
};

/// Parses a YAML number: decimal or exponent notation with optional sign, or `.nan`, `.inf`, `-.inf` (any
/// letter case, as OpenCV writes them). The whole text must be the number.
bool parseYamlNumber(std::string_view text, double* value);

/// Parses a decimal integer with optional sign; the whole text must be the integer.
bool parseYamlInteger(std::string_view text, long long* value);

}  // namespace fidpose
