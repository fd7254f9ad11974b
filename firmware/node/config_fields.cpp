// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/config_fields.hpp"

#include <cstdio>

namespace fidpose::node {

using scenario::YamlNode;

namespace {

std::string position(const YamlNode& node) {
  if (node.line <= 0) return {};
  return " (line " + std::to_string(node.line) + ", column " + std::to_string(node.column) + ")";
}

std::string numberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

ConfigFields::ConfigFields(const YamlNode* node, std::string path, std::string* error)
    : node_(node), path_(std::move(path)), error_(error) {
  if (node_ != nullptr && node_->isNull()) node_ = nullptr;  // `key:` with nothing below: all defaults
  if (node_ != nullptr && !node_->isMapping() && ok()) {
    *error_ = (path_.empty() ? std::string("the config") : path_) + ": must be a mapping of keys, not a " +
              yamlKindName(node_->kind) + position(*node_);
    node_ = nullptr;
  }
}

bool ConfigFields::has(std::string_view key) const { return value(key) != nullptr; }

std::string ConfigFields::pathOf(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

const YamlNode* ConfigFields::value(std::string_view key) const {
  return node_ == nullptr ? nullptr : node_->find(key);
}

void ConfigFields::allowKeys(std::initializer_list<std::string_view> keys) {
  if (node_ == nullptr || !ok()) return;
  for (const scenario::YamlEntry& entry : node_->entries) {
    bool known = false;
    for (std::string_view k : keys) known = known || entry.key == k;
    if (known) continue;
    std::string list;
    for (std::string_view k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
    *error_ = pathOf(entry.key) + ": unknown key (known here: " + list + ") (line " +
              std::to_string(entry.line) + ", column " + std::to_string(entry.column) + ")";
    return;
  }
}

ConfigFields ConfigFields::section(std::string_view key) {
  const YamlNode* child = value(key);
  return ConfigFields(ok() ? child : nullptr, pathOf(key), error_);
}

void ConfigFields::fail(std::string_view key, std::string_view message) {
  if (!ok()) return;
  const YamlNode* node = key.empty() ? node_ : value(key);
  *error_ = pathOf(key) + ": " + std::string(message) + (node != nullptr ? position(*node) : std::string());
}

void ConfigFields::failAt(std::string_view key, const YamlNode& node, std::string_view message) {
  if (!ok()) return;
  *error_ = pathOf(key) + ": " + std::string(message) + position(node);
}

void ConfigFields::require(std::string_view key) {
  if (ok() && value(key) == nullptr) *error_ = pathOf(key) + ": required key missing";
}

const YamlNode* ConfigFields::scalarOrFail(std::string_view key, const char* expected) {
  if (!ok()) return nullptr;
  const YamlNode* node = value(key);
  if (node == nullptr) return nullptr;
  if (!node->isScalar()) {
    failAt(key, *node, std::string("must be ") + expected + ", not a " + yamlKindName(node->kind));
    return nullptr;
  }
  return node;
}

void ConfigFields::integer(std::string_view key, std::int64_t lo, std::int64_t hi, int* out) {
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const YamlNode* node = scalarOrFail(key, expected.c_str());
  if (node == nullptr) return;
  std::int64_t v = 0;
  if (!scenario::scalarToInt(*node, &v) || v < lo || v > hi) {
    failAt(key, *node, "must be " + expected + ", not '" + node->text + "'");
    return;
  }
  *out = static_cast<int>(v);
}

void ConfigFields::number(std::string_view key, double lo, double hi, double* out, bool lo_open) {
  const std::string expected =
      std::string("a number in ") + (lo_open ? "(" : "[") + numberText(lo) + ", " + numberText(hi) + "]";
  const YamlNode* node = scalarOrFail(key, expected.c_str());
  if (node == nullptr) return;
  double v = 0.0;
  const bool in_range = scenario::scalarToDouble(*node, &v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!in_range) {
    failAt(key, *node, "must be " + expected + ", not '" + node->text + "'");
    return;
  }
  *out = v;
}

void ConfigFields::boolean(std::string_view key, bool* out) {
  const YamlNode* node = scalarOrFail(key, "true or false");
  if (node == nullptr) return;
  if (!scenario::scalarToBool(*node, out))
    failAt(key, *node, "must be true or false, not '" + node->text + "'");
}

void ConfigFields::text(std::string_view key, std::string* out, bool non_empty) {
  const YamlNode* node = scalarOrFail(key, "a text");
  if (node == nullptr) return;
  if (non_empty && node->text.empty()) {
    failAt(key, *node, "must not be empty");
    return;
  }
  *out = node->text;
}

void ConfigFields::choice(std::string_view key, std::initializer_list<std::string_view> choices,
                          std::string* out) {
  std::string list;
  for (std::string_view c : choices)
    list += (list.empty() ? "" : ", ") + (c.empty() ? "\"\"" : std::string(c));
  const std::string expected = "one of " + list;
  const YamlNode* node = scalarOrFail(key, expected.c_str());
  if (node == nullptr) return;
  for (std::string_view c : choices) {
    if (node->text == c) {
      *out = node->text;
      return;
    }
  }
  failAt(key, *node, "must be " + expected + ", not '" + node->text + "'");
}

void ConfigFields::path(std::string_view key, const std::string& base_dir, std::string* out, bool non_empty) {
  std::string raw;
  const bool present = has(key);
  text(key, &raw, non_empty);
  if (ok() && present) *out = resolvePath(base_dir, raw);
}

std::string resolvePath(const std::string& base_dir, const std::string& path) {
  if (path.empty() || path.front() == '/' || base_dir.empty()) return path;
  if (base_dir.back() == '/') return base_dir + path;
  return base_dir + "/" + path;
}

}  // namespace fidpose::node
