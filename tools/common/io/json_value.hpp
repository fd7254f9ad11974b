// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace fidpose::tools {

/// A parsed JSON value, for the tools' own inputs and the CLI tests (lexed by nlohmann-json). Stricter than
/// JSON itself: a number that does not fit a double (1e999), a member name repeated in one object, an
/// unpaired UTF-16 surrogate and nesting past 200 levels are errors.
class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  JsonValue() = default;

  /// Parses one JSON document (surrounding whitespace allowed). Throws ToolError naming the byte offset
  /// and what was expected when the text is not valid JSON.
  static JsonValue parse(std::string_view text);

  [[nodiscard]] Type type() const { return type_; }
  [[nodiscard]] bool isNull() const { return type_ == Type::kNull; }
  [[nodiscard]] bool isNumber() const { return type_ == Type::kNumber; }
  [[nodiscard]] bool isString() const { return type_ == Type::kString; }
  [[nodiscard]] bool isArray() const { return type_ == Type::kArray; }
  [[nodiscard]] bool isObject() const { return type_ == Type::kObject; }

  /// Typed access; each throws ToolError when the value has another type.
  [[nodiscard]] bool asBool() const;
  [[nodiscard]] double asNumber() const;
  [[nodiscard]] int asInt() const;
  [[nodiscard]] const std::string& asString() const;
  [[nodiscard]] const std::vector<JsonValue>& asArray() const;
  [[nodiscard]] const std::map<std::string, JsonValue>& asObject() const;

  /// Whether an object has member `name`.
  [[nodiscard]] bool has(const std::string& name) const;
  /// Member `name` of an object; throws ToolError when absent.
  [[nodiscard]] const JsonValue& operator[](const std::string& name) const;
  /// Element `i` of an array; throws ToolError when out of range.
  [[nodiscard]] const JsonValue& operator[](std::size_t i) const;
  [[nodiscard]] std::size_t size() const;

 private:
  friend class JsonParser;

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> array_;
  std::map<std::string, JsonValue> object_;
};

/// Largest JSON or JSON-lines input the tools read (a JSON file, a truth file, a pose log), bytes.
inline constexpr std::size_t kMaxJsonInputBytes = std::size_t{256} << 20;

/// The whole text of the JSON or JSON-lines input `path`, `what` naming it in errors ("the truth file").
/// Only a regular file is opened (platform::readTextFile): a folder, a FIFO (refused at once, never
/// waited on), a device, a symbolic link loop, a file without read permission or larger than
/// kMaxJsonInputBytes throws ToolError naming `what`, the path and the real cause.
std::string readJsonInputText(const std::string& path, const std::string& what);

/// Reads and parses a JSON file (readJsonInputText); throws ToolError naming the file on failure.
JsonValue readJsonFile(const std::string& path);

}  // namespace fidpose::tools
