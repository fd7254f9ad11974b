// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include "scenario/yaml_tree.hpp"

namespace fidpose::node {

/// Reads the fields of one YAML mapping of the node's config, checking each against its range and
/// keeping the first error, which names the key path and its line ("camera.v4l2.width: must be an
/// integer in [16, 8192] (line 4, column 10)"). Absent keys leave the output at its default. Init-time.
///
///     ConfigFields cam(root.find("camera"), "camera", &error);
///     cam.allowKeys({"backend", "v4l2"});
///     cam.integer("buffers", 2, 32, &buffers);
///     if (!cam.ok()) ...
class ConfigFields {
 public:
  /// `node` may be null (the section is absent: every read keeps its default). `path` is the section's
  /// key path ("" for the root). `error` collects the first failure and is shared by nested sections.
  ConfigFields(const scenario::YamlNode* node, std::string path, std::string* error);

  /// True while no error has been recorded (by this or any section sharing the error).
  [[nodiscard]] bool ok() const { return error_->empty(); }
  /// True when the section is present in the file.
  [[nodiscard]] bool present() const { return node_ != nullptr; }
  /// True when `key` is present in this section.
  [[nodiscard]] bool has(std::string_view key) const;
  /// The key path of `key` in this section ("camera.v4l2.width").
  [[nodiscard]] std::string pathOf(std::string_view key) const;

  /// Fails on any key not in `keys` ("camera.v4l2.widht: unknown key (known: ...)").
  void allowKeys(std::initializer_list<std::string_view> keys);
  /// The nested mapping `key` (null node when absent; an error when present but not a mapping).
  ConfigFields section(std::string_view key);
  /// An error for `key` (or the section itself when `key` is empty) with `message`.
  void fail(std::string_view key, std::string_view message);
  /// Fails when `key` is absent.
  void require(std::string_view key);

  void integer(std::string_view key, std::int64_t lo, std::int64_t hi, int* out);
  /// A finite number in [lo, hi] (or (lo, hi] when `lo_open`).
  void number(std::string_view key, double lo, double hi, double* out, bool lo_open = false);
  void boolean(std::string_view key, bool* out);
  /// Any scalar as text (numbers too); `non_empty` refuses "".
  void text(std::string_view key, std::string* out, bool non_empty = false);
  /// A scalar that must be one of `choices`.
  void choice(std::string_view key, std::initializer_list<std::string_view> choices, std::string* out);
  /// A file path; relative ones are resolved against `base_dir` ("" stays "").
  void path(std::string_view key, const std::string& base_dir, std::string* out, bool non_empty = false);
  /// The node of `key` (null when absent), for values the caller checks itself.
  [[nodiscard]] const scenario::YamlNode* value(std::string_view key) const;
  /// Records an error about `node` (a value found with value()) under `key`.
  void failAt(std::string_view key, const scenario::YamlNode& node, std::string_view message);

 private:
  const scenario::YamlNode* scalarOrFail(std::string_view key, const char* expected);

  const scenario::YamlNode* node_;
  std::string path_;
  std::string* error_;
};

/// `path` resolved against `base_dir`: unchanged when absolute, when `base_dir` is empty or `path` is "".
std::string resolvePath(const std::string& base_dir, const std::string& path);

}  // namespace fidpose::node
