// SPDX-License-Identifier: Apache-2.0
#pragma once

// A reader for the YAML that people write scene files in (camera block, targets with marker lists,
// trajectories as lists of poses). It builds a tree of std::string / std::vector nodes, so it allocates:
// init-time and host use only, never on the frame path. No exceptions: failures return a YamlError.
//
// The subset, strict (anything else is refused with an error naming line and column):
// - one document: optional `%YAML 1.x` directive (then `---` is required), optional `---` start and
//   `...` end lines (nothing else on them), `#` comments (at a line start or after a space), blank lines;
//   LF or CRLF line ends; an optional UTF-8 byte order mark;
// - block mappings by indentation (spaces only), keys `[A-Za-z_][A-Za-z0-9_.-]*` or quoted, then `:` and a
//   space or the line end; block sequences `- item`, where the item may be a block mapping or sequence
//   starting on the dash's line (`- name: a` with the next keys aligned with `name`); a sequence that is a
//   mapping value may be indented or at the key's own indentation;
// - flow sequences `[a, b]` and flow mappings `{k: v}`, nested, spanning lines, with comments, a trailing
//   comma allowed; `{"k":v}` (no space after the quoted key's colon) is accepted as in JSON;
// - scalars: plain (one line; ends at ` #`, the line end and, in flow context, at `, [ ] { }`),
//   double-quoted with the escapes \" \\ \/ \n \t and \uXXXX (a surrogate or \u0000 refused; the result
//   is UTF-8), single-quoted with '' for a quote. Quoted scalars end on their line.
// Refused: anchors `&`, aliases `*`, tags `!`, block scalars `|` `>`, complex keys `?`, plain values
// starting with `?`, `%`, `@` or a backtick (and `:` in flow context), `key: value` inside `[...]`,
// duplicate keys, tabs in indentation, control characters (tabs aside), multi-line plain scalars, a second
// document, inputs over kYamlMaxInputBytes, nesting deeper than kYamlMaxDepth collections. The text is not
// checked to be valid UTF-8.
//
// Scalars keep their text: numbers, `true`, `null` and `~` are not interpreted by the tree; the
// scalarTo* helpers convert on request. Columns count bytes, 1-based.
//
// Example:
//   YamlNode root;
//   const YamlError error = parseYaml(text, &root);
//   if (!error.ok()) { report(error.toString()); return; }  // "line 12, column 5: duplicate key 'fx' ..."
//   const YamlNode* camera = root.find("camera");
//   const YamlNode* fx = camera != nullptr ? camera->find("fx") : nullptr;
//   double fx_px = 0.0;
//   if (fx == nullptr || !scalarToDouble(*fx, &fx_px)) { /* "camera.fx: expected a number" */ }

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fidpose::scenario {

/// Largest input parseYaml accepts, in bytes (16 MiB).
inline constexpr std::size_t kYamlMaxInputBytes = std::size_t{16} << 20;
/// Deepest nesting of collections (block and flow together; a root mapping is level 1).
inline constexpr int kYamlMaxDepth = 32;

struct YamlEntry;

/// One node of a parsed YAML document: null, a scalar (its decoded text), a sequence or a mapping.
struct YamlNode {
  /// What the node holds.
  enum class Kind : std::uint8_t {
    kNull,      ///< no value: `key:` with nothing below, `- ` with nothing, `{k: }`, an empty document
    kScalar,    ///< plain or quoted text
    kSequence,  ///< `- a` lines or `[a, b]`; see `items`
    kMapping,   ///< `k: v` lines or `{k: v}`; see `entries`
  };

  Kind kind = Kind::kNull;         ///< what the node holds
  std::string text;                ///< scalar: its text, quotes removed and escapes decoded
  bool quoted = false;             ///< scalar: written in single or double quotes (a string, never a number)
  bool flow = false;               ///< collection: written as `[...]` or `{...}`
  int line = 0;                    ///< 1-based line where the node starts (0: empty document)
  int column = 0;                  ///< 1-based byte column where it starts; a null value: just after the
                                   ///< ':' or '-' that introduces it
  std::vector<YamlNode> items;     ///< sequence: its items in order
  std::vector<YamlEntry> entries;  ///< mapping: its entries in file order (keys unique)

  /// The value of mapping entry `key`, or null when absent or when this node is not a mapping.
  [[nodiscard]] const YamlNode* find(std::string_view key) const;
  /// True for a null node.
  [[nodiscard]] bool isNull() const { return kind == Kind::kNull; }
  /// True for a scalar.
  [[nodiscard]] bool isScalar() const { return kind == Kind::kScalar; }
  /// True for a sequence.
  [[nodiscard]] bool isSequence() const { return kind == Kind::kSequence; }
  /// True for a mapping.
  [[nodiscard]] bool isMapping() const { return kind == Kind::kMapping; }
};

/// One `key: value` of a mapping.
struct YamlEntry {
  std::string key;          ///< the key, quotes removed and escapes decoded
  bool key_quoted = false;  ///< the key was written in quotes
  int line = 0;             ///< 1-based line of the key
  int column = 0;           ///< 1-based byte column of the key
  YamlNode value;           ///< the value (kNull when none)
};

/// The outcome of parseYaml: success (empty message) or where and what went wrong.
struct YamlError {
  int line = 0;         ///< 1-based line of the problem; 0 when it concerns the whole input
  int column = 0;       ///< 1-based byte column of the problem; 0 with line 0
  std::string message;  ///< what is wrong, without the position; empty on success

  /// True on success.
  [[nodiscard]] bool ok() const { return message.empty(); }
  /// "line 12, column 5: <message>" ("<message>" alone when line is 0; "ok" on success).
  [[nodiscard]] std::string toString() const;
};

/// Parses one YAML document of the subset above into `*root` (a mapping, a sequence, a scalar, or null
/// for an empty document). On failure `*root` is left untouched and the error names line and column.
/// `root` may be null to only check the text.
YamlError parseYaml(std::string_view text, YamlNode* root);

/// A short name of a node kind ("null", "scalar", "sequence", "mapping"), for error messages.
const char* yamlKindName(YamlNode::Kind kind);

/// Converts an unquoted scalar to a finite double: optional sign, digits with an optional fraction
/// (`1`, `-2`, `0.5`, `.5`, `1.`) and an optional exponent (`1e-3`). Refused (false, `*value` untouched):
/// quoted scalars, nan/inf in any spelling, hexadecimal, leading zeros (`007`, read as octal by YAML 1.1),
/// values out of the range of a double, anything else after the number.
bool scalarToDouble(const YamlNode& node, double* value);

/// Converts an unquoted scalar to an int64: optional sign and decimal digits, no leading zeros, within
/// the int64 range. False (and `*value` untouched) otherwise.
bool scalarToInt(const YamlNode& node, std::int64_t* value);

/// Converts an unquoted scalar `true` or `false` (exactly, lower case) to a bool. False otherwise.
bool scalarToBool(const YamlNode& node, bool* value);

}  // namespace fidpose::scenario
