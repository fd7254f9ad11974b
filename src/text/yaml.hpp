// SPDX-License-Identifier: Apache-2.0
#pragma once

// The one YAML reader of the project: libyaml's parser (YAML 1.1) turned into a tree of nodes, with the
// rules all our text files share. Every reader of calibration, marker map, scene and node config files
// goes through it (with text/fields.hpp on top). It allocates: init time and host tools only, never the
// frame path. No exceptions: failures return a ParseError naming line and column.
//
// What it adds to libyaml:
// - OpenCV's header line `%YAML:1.0` (cv::FileStorage's non-standard form of the directive) is read as a
//   comment; a standard `%YAML 1.1` directive is libyaml's own.
// - Bytes, the same rule for every file: the text is UTF-8. A UTF-8 byte order mark as its very first
//   bytes is accepted and skipped (lines and columns count from after it, so they are the same with or
//   without it); a byte order mark anywhere else is refused (an invisible character that would make two
//   equal-looking keys differ), as is a UTF-16 one at the start. A NUL byte anywhere is refused with its
//   line and column ("a NUL byte (line 4, column 9)"), before libyaml reads the text.
// - Tags: `!!name` (e.g. OpenCV's `!!opencv-matrix`) is kept on a mapping as "name", any other tag in
//   full; the schema readers decide what a tag means. Tags on scalars and sequences are refused (a tag
//   would change what a number means).
// - Refused with an error: anchors and aliases, keys that are not scalars, duplicate keys, a second
//   document, inputs over limits.max_bytes, nesting deeper than limits.max_depth, more than
//   limits.max_nodes nodes, and whatever libyaml refuses.
// - Scalars keep their text: numbers, `true`, `null` and `~` are interpreted by the helpers below on
//   request, by one rule (parseDecimal, parseInteger). A plain empty scalar (`key:` with nothing) is null.
//
// Lines and columns are 1-based; columns count characters, as libyaml does. A duplicate key's error also
// names its key path; a bad byte (invalid UTF-8, a control character) is placed at its own line and column.
//
//   YamlNode root;
//   const ParseError error = parseYaml(text, &root);
//   if (!error.ok()) { report(error.message); return; }  // "camera.fx: duplicate key 'fx' (line 12, column
//   5)"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/parse_error.hpp"

namespace fidpose {

/// Bounds on what parseYaml accepts.
struct YamlLimits {
  std::size_t max_bytes = std::size_t{16} << 20;  ///< input size (16 MiB)
  int max_depth = 32;                             ///< nesting of collections; a root mapping is level 1
  std::size_t max_nodes = std::size_t{1} << 20;   ///< scalars, sequences and mappings together
};

struct YamlEntry;

/// One node of a parsed YAML document: null, a scalar (its decoded text), a sequence or a mapping.
struct YamlNode {
  /// What the node holds.
  enum class Kind : std::uint8_t {
    kNull,      ///< no value: `key:` with nothing, `- ` with nothing, an empty document
    kScalar,    ///< plain, quoted or block text
    kSequence,  ///< `- a` lines or `[a, b]`; see `items`
    kMapping,   ///< `k: v` lines or `{k: v}`; see `entries`
  };

  Kind kind = Kind::kNull;         ///< what the node holds
  std::string text;                ///< scalar: its text, quotes removed and escapes decoded
  std::string tag;                 ///< mapping: its tag ("opencv-matrix" for `!!opencv-matrix`); else empty
  bool quoted = false;             ///< scalar: not plain (quoted or block): a string, never a number
  bool flow = false;               ///< collection: written as `[...]` or `{...}`
  int line = 0;                    ///< 1-based line where the node starts (0: empty document); for a
                                   ///< block collection under a key, the key's line
  int column = 0;                  ///< 1-based column where it starts (or its key's)
  std::vector<YamlNode> items;     ///< sequence: its items in order
  std::vector<YamlEntry> entries;  ///< mapping: its entries in file order (keys unique)

  /// The value of mapping entry `key`, or null when absent or when this node is not a mapping.
  [[nodiscard]] const YamlNode* find(std::string_view key) const;
  /// The entry `key` (key and its position), or null.
  [[nodiscard]] const YamlEntry* findEntry(std::string_view key) const;
  [[nodiscard]] bool isNull() const { return kind == Kind::kNull; }
  [[nodiscard]] bool isScalar() const { return kind == Kind::kScalar; }
  [[nodiscard]] bool isSequence() const { return kind == Kind::kSequence; }
  [[nodiscard]] bool isMapping() const { return kind == Kind::kMapping; }
};

/// One `key: value` of a mapping.
struct YamlEntry {
  std::string key;          ///< the key, quotes removed and escapes decoded
  bool key_quoted = false;  ///< the key was written in quotes
  int line = 0;             ///< 1-based line of the key
  int column = 0;           ///< 1-based column of the key
  YamlNode value;           ///< the value (kNull when none)
};

/// Parses one YAML document into `*root` (a mapping, a sequence, a scalar, or null for an empty
/// document). On failure `*root` is left untouched and the error names line and column. `root` may be
/// null to only check the text.
ParseError parseYaml(std::string_view text, YamlNode* root, const YamlLimits& limits = {});

/// A short name of a node kind ("null", "scalar", "sequence", "mapping"), for error messages.
const char* yamlKindName(YamlNode::Kind kind);

/// The one number rule of our text files: an optional sign, decimal digits with an optional fraction
/// (`1`, `-2`, `0.5`, `.5`, `1.`) and an optional exponent (`1e-3`, `4.2E+01`), the whole text, giving a
/// finite double. Refused: nan and inf in any spelling, hexadecimal, leading zeros (`007`, octal in YAML
/// 1.1), out-of-range values, anything else. `*value` is untouched when refused. Allocation-free.
bool parseDecimal(std::string_view text, double* value);

/// An optional sign and decimal digits without leading zeros, within the int64 range.
bool parseInteger(std::string_view text, std::int64_t* value);

/// parseDecimal on an unquoted scalar.
bool scalarToDouble(const YamlNode& node, double* value);
/// parseInteger on an unquoted scalar.
bool scalarToInt(const YamlNode& node, std::int64_t* value);
/// An unquoted scalar `true` or `false` (exactly, lower case).
bool scalarToBool(const YamlNode& node, bool* value);

}  // namespace fidpose
