// SPDX-License-Identifier: Apache-2.0
#include "text/fields.hpp"

#include <algorithm>
#include <cstdio>

namespace fidpose {

namespace {

std::string numberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string listOf(std::initializer_list<std::string_view> names) {
  std::string list;
  for (std::string_view n : names) list += (list.empty() ? "" : ", ") + (n.empty() ? "\"\"" : std::string(n));
  return list;
}

}  // namespace

std::string joinPath(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  if (key.empty()) return std::string(path);
  std::string s(path);
  s += '.';
  s += key;
  return s;
}

std::string indexPath(std::string_view path, std::size_t index) {
  return std::string(path) + "[" + std::to_string(index) + "]";
}

std::string shownValue(const YamlNode& node) {
  switch (node.kind) {
    case YamlNode::Kind::kScalar: {
      std::string s(1, '\'');
      s.append(node.text, 0, std::min<std::size_t>(node.text.size(), 40));
      s.append(node.text.size() > 40 ? "...'" : "'");
      return s;
    }
    case YamlNode::Kind::kMapping: return "a mapping";
    case YamlNode::Kind::kSequence: return "a sequence";
    case YamlNode::Kind::kNull: break;
  }
  return "nothing";
}

std::string resolvePath(const std::string& base_dir, const std::string& path) {
  if (path.empty() || path.front() == '/' || base_dir.empty()) return path;
  if (base_dir.back() == '/') return base_dir + path;
  return base_dir + "/" + path;
}

Fields::Fields(const YamlNode* node, std::string path, ParseError* error, std::string_view tag)
    : node_(node), path_(std::move(path)), error_(error) {
  if (node_ != nullptr && node_->isNull()) node_ = nullptr;  // `key:` with nothing below: all defaults
  if (node_ == nullptr || !ok()) return;
  if (!node_->isMapping()) {
    failAt(*node_, path_.empty() ? "the document" : path_,
           "must be a mapping of keys, not " + shownValue(*node_));
    node_ = nullptr;
  } else if (!node_->tag.empty() && node_->tag != tag) {
    failAt(*node_, path_,
           "unexpected tag '!!" + node_->tag + "'" +
               (tag.empty() ? std::string() : " (expected !!" + std::string(tag) + ")"));
    node_ = nullptr;
  }
}

std::string Fields::pathOf(std::string_view key) const { return joinPath(path_, key); }

const YamlNode* Fields::value(std::string_view key) const {
  return node_ == nullptr ? nullptr : node_->find(key);
}

bool Fields::allowKeys(std::initializer_list<std::string_view> keys) {
  if (!ok()) return false;
  if (node_ == nullptr) return true;
  for (const YamlEntry& entry : node_->entries) {
    bool known = false;
    for (std::string_view k : keys) known = known || entry.key == k;
    if (known) continue;
    *error_ = ParseError::failure(StatusCode::kParseError, entry.line, entry.column, pathOf(entry.key),
                                  "unknown key (known here: %s)", listOf(keys).c_str());
    return false;
  }
  return true;
}

Fields Fields::section(std::string_view key, std::string_view tag) {
  return Fields(ok() ? value(key) : nullptr, pathOf(key), error_, tag);
}

bool Fields::require(std::string_view key) {
  if (!ok()) return false;
  if (value(key) != nullptr) return true;
  if (node_ == nullptr || path_.empty()) {  // an absent section, or the document: no useful position
    *error_ = ParseError::failure(StatusCode::kNotFound, 0, 0, pathOf(key), "required key missing");
    return false;
  }
  return failAt(*node_, pathOf(key), "required key missing", StatusCode::kNotFound);
}

bool Fields::fail(std::string_view key, std::string_view message, StatusCode code) {
  if (!ok()) return false;
  const YamlNode* node = key.empty() ? nullptr : value(key);
  if (node == nullptr && !path_.empty()) node = node_;
  if (node == nullptr) {
    *error_ = ParseError::failure(code, 0, 0, pathOf(key), "%.*s", static_cast<int>(message.size()),
                                  message.data());
    return false;
  }
  return failAt(*node, pathOf(key), message, code);
}

bool Fields::failAt(const YamlNode& node, std::string_view path, std::string_view message, StatusCode code) {
  if (!ok()) return false;
  *error_ = ParseError::failure(code, node.line, node.column, path, "%.*s", static_cast<int>(message.size()),
                                message.data());
  return false;
}

const YamlNode* Fields::scalarOrFail(std::string_view key, std::string_view expected) {
  if (!ok()) return nullptr;
  const YamlNode* node = value(key);
  if (node == nullptr || node->isScalar()) return node;
  failAt(*node, pathOf(key), "must be " + std::string(expected) + ", not " + shownValue(*node));
  return nullptr;
}

bool Fields::integer(std::string_view key, std::int64_t lo, std::int64_t hi, std::int64_t* out) {
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const YamlNode* node = scalarOrFail(key, expected);
  if (node == nullptr) return ok();
  std::int64_t v = 0;
  if (!scalarToInt(*node, &v) || v < lo || v > hi) {
    return failAt(*node, pathOf(key), "must be " + expected + ", not " + shownValue(*node));
  }
  *out = v;
  return true;
}

bool Fields::integer(std::string_view key, std::int64_t lo, std::int64_t hi, int* out) {
  std::int64_t v = *out;
  if (!integer(key, lo, hi, &v)) return false;
  *out = static_cast<int>(v);
  return true;
}

bool Fields::number(std::string_view key, double lo, double hi, double* out, bool lo_open) {
  const std::string expected =
      std::string("a number in ") + (lo_open ? "(" : "[") + numberText(lo) + ", " + numberText(hi) + "]";
  const YamlNode* node = scalarOrFail(key, expected);
  if (node == nullptr) return ok();
  double v = 0.0;
  const bool in_range = scalarToDouble(*node, &v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!in_range) return failAt(*node, pathOf(key), "must be " + expected + ", not " + shownValue(*node));
  *out = v;
  return true;
}

bool Fields::boolean(std::string_view key, bool* out) {
  const YamlNode* node = scalarOrFail(key, "true or false");
  if (node == nullptr) return ok();
  if (!scalarToBool(*node, out)) {
    return failAt(*node, pathOf(key), "must be true or false, not " + shownValue(*node));
  }
  return true;
}

bool Fields::text(std::string_view key, std::string* out, bool non_empty) {
  const YamlNode* node = scalarOrFail(key, "a text");
  if (node == nullptr) return ok();
  if (non_empty && node->text.empty()) return failAt(*node, pathOf(key), "must not be empty");
  *out = node->text;
  return true;
}

bool Fields::choice(std::string_view key, std::initializer_list<std::string_view> choices, std::string* out) {
  const std::string expected = "one of " + listOf(choices);
  const YamlNode* node = scalarOrFail(key, expected);
  if (node == nullptr) return ok();
  for (std::string_view c : choices) {
    if (node->text == c) {
      *out = node->text;
      return true;
    }
  }
  return failAt(*node, pathOf(key), "must be " + expected + ", not " + shownValue(*node));
}

bool Fields::path(std::string_view key, const std::string& base_dir, std::string* out, bool non_empty) {
  std::string raw;
  const bool present = has(key);
  if (!text(key, &raw, non_empty)) return false;
  if (present) *out = resolvePath(base_dir, raw);
  return true;
}

bool Fields::numbers(std::string_view key, double* out, int n_min, int n_max, int* count) {
  if (count != nullptr) *count = 0;
  if (!ok()) return false;
  const YamlNode* node = value(key);
  if (node == nullptr) return true;
  return numbersAt(*node, pathOf(key), out, n_min, n_max, count);
}

bool Fields::numbersAt(const YamlNode& node, std::string_view path, double* out, int n_min, int n_max,
                       int* count) {
  if (count != nullptr) *count = 0;
  if (!ok()) return false;
  const std::string expected = n_min == n_max
                                   ? std::to_string(n_max) + " numbers"
                                   : std::to_string(n_min) + " to " + std::to_string(n_max) + " numbers";
  if (!node.isSequence())
    return failAt(node, path, "must be a sequence of " + expected + ", not " + shownValue(node));
  const int n = static_cast<int>(node.items.size());
  if (n < n_min || n > n_max) {
    return failAt(node, path, "must hold " + expected + ", not " + std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    const YamlNode& item = node.items[static_cast<std::size_t>(i)];
    double v = 0.0;
    if (!scalarToDouble(item, &v)) {
      return failAt(item, indexPath(path, static_cast<std::size_t>(i)),
                    "must be a finite number, not " + shownValue(item));
    }
    out[i] = v;
  }
  if (count != nullptr) *count = n;
  return true;
}

}  // namespace fidpose
