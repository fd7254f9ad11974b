// SPDX-License-Identifier: Apache-2.0
#pragma once

// The one field reader of our text files, over a parsed YAML tree (text/yaml.hpp): unknown keys refused,
// numbers and integers checked against their ranges, required keys, key paths ("targets[1].grid.side_m"),
// and the first error kept in a ParseError shared by every section of a document. The calibration, map,
// scene and node config readers are built on it. Init time and host tools (it allocates key paths).
//
//   ParseError error;
//   Fields root(&tree, "", &error);
//   root.allowKeys({"camera", "map"});
//   Fields camera = root.section("camera");
//   camera.integer("width", 16, 8192, &width);   // absent: width keeps its default
//   if (!error.ok()) report(error.message);      // "camera.width: must be an integer in [16, 8192], not
//                                                // '9000' (line 3, column 10)"

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include "core/parse_error.hpp"
#include "text/yaml.hpp"

namespace fidpose {

/// The fields of one mapping (a section) of a document. Every read returns true when the value was read
/// or is absent (the output keeps its default), false on an error or once any section sharing the error
/// has failed.
class Fields {
 public:
  /// `node` may be null or a YAML null (the section is absent: reads keep their defaults). `path` is the
  /// section's key path ("" for the root). `error` collects the first failure, shared by nested sections.
  /// A present node that is not a mapping is an error; so is a tag other than `tag` (no tag is always
  /// accepted; `tag` "" accepts none).
  Fields(const YamlNode* node, std::string path, ParseError* error, std::string_view tag = {});

  /// True while no error has been recorded (by this or any section sharing the error).
  [[nodiscard]] bool ok() const { return error_->ok(); }
  /// True when the section is present (a mapping).
  [[nodiscard]] bool present() const { return node_ != nullptr; }
  /// The mapping (null when absent).
  [[nodiscard]] const YamlNode* node() const { return node_; }
  /// The section's key path.
  [[nodiscard]] const std::string& path() const { return path_; }
  /// True when `key` is present in this section.
  [[nodiscard]] bool has(std::string_view key) const { return value(key) != nullptr; }
  /// The key path of `key` in this section ("camera.v4l2.width"); the section's own for "".
  [[nodiscard]] std::string pathOf(std::string_view key) const;
  /// The node of `key` (null when absent), for values the caller checks itself.
  [[nodiscard]] const YamlNode* value(std::string_view key) const;

  /// Fails on the first key not among `keys` ("camera.widht: unknown key (known here: width, height)").
  bool allowKeys(std::initializer_list<std::string_view> keys);
  /// The nested mapping `key` (absent when `key` is absent or null), which may carry the tag `tag`.
  Fields section(std::string_view key, std::string_view tag = {});
  /// Fails when `key` is absent ("camera.fx: required key missing").
  bool require(std::string_view key);
  /// Records `message` for `key` (at its value, or at the section for an absent key or "", but with no
  /// position at the document's root); false.
  bool fail(std::string_view key, std::string_view message, StatusCode code = StatusCode::kParseError);
  /// Records `message` for `path` at `node` (a value found with value() or inside it); false.
  bool failAt(const YamlNode& node, std::string_view path, std::string_view message,
              StatusCode code = StatusCode::kParseError);

  /// An integer in [lo, hi].
  bool integer(std::string_view key, std::int64_t lo, std::int64_t hi, std::int64_t* out);
  bool integer(std::string_view key, std::int64_t lo, std::int64_t hi, int* out);
  /// A finite number in [lo, hi] (or (lo, hi] when `lo_open`).
  bool number(std::string_view key, double lo, double hi, double* out, bool lo_open = false);
  /// true or false.
  bool boolean(std::string_view key, bool* out);
  /// Any scalar as text (numbers too); `non_empty` refuses "".
  bool text(std::string_view key, std::string* out, bool non_empty = false);
  /// A scalar that must be one of `choices`.
  bool choice(std::string_view key, std::initializer_list<std::string_view> choices, std::string* out);
  /// A file path; a relative one is resolved against `base_dir` (see resolvePath).
  bool path(std::string_view key, const std::string& base_dir, std::string* out, bool non_empty = false);
  /// A sequence of between n_min and n_max finite numbers (flow or block) into `out`; `*count` (when
  /// given) receives how many. Absent: true with *count 0.
  bool numbers(std::string_view key, double* out, int n_min, int n_max, int* count = nullptr);
  /// As numbers(), for a sequence node found by the caller, named `path` in errors.
  bool numbersAt(const YamlNode& node, std::string_view path, double* out, int n_min, int n_max,
                 int* count = nullptr);

 private:
  const YamlNode* scalarOrFail(std::string_view key, std::string_view expected);

  const YamlNode* node_ = nullptr;
  std::string path_;
  ParseError* error_;
};

/// `path` resolved against `base_dir`: unchanged when absolute, when `base_dir` is empty or `path` is "".
std::string resolvePath(const std::string& base_dir, const std::string& path);

/// "a.b" and "a[3]": key paths.
std::string joinPath(std::string_view path, std::string_view key);
std::string indexPath(std::string_view path, std::size_t index);

/// How a value is shown in an error: a scalar in quotes (cut at 40 bytes), else "a mapping", ...
std::string shownValue(const YamlNode& node);

}  // namespace fidpose
