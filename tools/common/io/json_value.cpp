// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/json_value.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "platform/files/text_file.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

/// Builds a JsonValue from nlohmann's SAX events. nlohmann does the lexing (numbers, escapes, UTF-8 and
/// surrogate pairs, and refuses a number that overflows a double, e.g. 1e999); this adds what JSON leaves
/// to the reader: a repeated member name in one object is an error (RFC 8259 says such an object's
/// meaning is unpredictable), and nesting is bounded.
class JsonParser {
 public:
  using Json = nlohmann::json;

  static JsonValue document(std::string_view text) {
    JsonParser parser;
    const bool ok = Json::sax_parse(text.begin(), text.end(), &parser, Json::input_format_t::json, true);
    if (!ok || !parser.error_.empty()) {
      throw ToolError(parser.error_.empty() ? std::string("invalid JSON") : parser.error_);
    }
    return std::move(parser.root_);
  }

  // The SAX interface (nlohmann::json_sax). Each returns false to stop at the first problem.
  bool null() { return put(JsonValue{}); }
  bool boolean(bool b) {
    JsonValue v;
    v.type_ = JsonValue::Type::kBool;
    v.bool_ = b;
    return put(std::move(v));
  }
  bool number_integer(Json::number_integer_t n) { return number(static_cast<double>(n)); }
  bool number_unsigned(Json::number_unsigned_t n) { return number(static_cast<double>(n)); }
  bool number_float(Json::number_float_t n, const Json::string_t& /*text*/) { return number(n); }
  bool string(Json::string_t& s) {
    JsonValue v;
    v.type_ = JsonValue::Type::kString;
    v.string_ = std::move(s);
    return put(std::move(v));
  }
  bool binary(Json::binary_t& /*b*/) { return fail("binary values are not JSON"); }
  bool start_object(std::size_t /*elements*/) { return open(JsonValue::Type::kObject); }
  bool key(Json::string_t& name) {
    JsonValue& object = *open_.back();
    if (object.object_.count(name) != 0) return fail("member \"" + name + "\" appears twice in one object");
    key_ = std::move(name);
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t /*elements*/) { return open(JsonValue::Type::kArray); }
  bool end_array() { return close(); }
  bool parse_error(std::size_t position, const std::string& /*token*/, const nlohmann::detail::exception& e) {
    // nlohmann's message carries its own "[json.exception...]" prefix and position; keep ours uniform.
    std::string what = e.what();
    const std::size_t colon = what.find("error: ");
    if (colon != std::string::npos) what = what.substr(colon + 7);
    error_ = "invalid JSON at byte " + std::to_string(position > 0 ? position - 1 : 0) + ": " + what;
    return false;
  }

 private:
  static constexpr std::size_t kMaxDepth = 200;

  bool fail(const std::string& what) {
    if (error_.empty()) error_ = "invalid JSON: " + what;
    return false;
  }

  bool number(double n) {
    if (!std::isfinite(n)) return fail("number out of range");
    JsonValue v;
    v.type_ = JsonValue::Type::kNumber;
    v.number_ = n;
    return put(std::move(v));
  }

  /// Places a value at the current position: the document, the next array element or the member named by
  /// the last key. Returns where it now lives (stable: map nodes do not move, and an array is only appended
  /// to while it is the innermost open container).
  JsonValue* place(JsonValue v) {
    if (open_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    JsonValue& parent = *open_.back();
    if (parent.type_ == JsonValue::Type::kArray) {
      parent.array_.push_back(std::move(v));
      return &parent.array_.back();
    }
    return &(parent.object_[key_] = std::move(v));
  }

  bool put(JsonValue v) {
    place(std::move(v));
    return true;
  }

  bool open(JsonValue::Type type) {
    if (open_.size() >= kMaxDepth) return fail("nested deeper than " + std::to_string(kMaxDepth));
    JsonValue v;
    v.type_ = type;
    open_.push_back(place(std::move(v)));
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  JsonValue root_;
  std::vector<JsonValue*> open_;
  std::string key_;
  std::string error_;
};

JsonValue JsonValue::parse(std::string_view text) { return JsonParser::document(text); }

namespace {
[[noreturn]] void wrongType(const char* wanted) {
  throw ToolError(std::string("JSON value is not ") + wanted);
}
}  // namespace

bool JsonValue::asBool() const {
  if (type_ != Type::kBool) wrongType("a boolean");
  return bool_;
}

double JsonValue::asNumber() const {
  if (type_ != Type::kNumber) wrongType("a number");
  return number_;
}

int JsonValue::asInt() const {
  const double n = asNumber();
  if (n != std::floor(n) || std::abs(n) > 2e9) wrongType("an integer");
  return static_cast<int>(n);
}

const std::string& JsonValue::asString() const {
  if (type_ != Type::kString) wrongType("a string");
  return string_;
}

const std::vector<JsonValue>& JsonValue::asArray() const {
  if (type_ != Type::kArray) wrongType("an array");
  return array_;
}

const std::map<std::string, JsonValue>& JsonValue::asObject() const {
  if (type_ != Type::kObject) wrongType("an object");
  return object_;
}

bool JsonValue::has(const std::string& name) const {
  return type_ == Type::kObject && object_.count(name) != 0;
}

const JsonValue& JsonValue::operator[](const std::string& name) const {
  const auto& members = asObject();
  const auto it = members.find(name);
  if (it == members.end()) throw ToolError("JSON object has no member \"" + name + "\"");
  return it->second;
}

const JsonValue& JsonValue::operator[](std::size_t i) const {
  const auto& elements = asArray();
  if (i >= elements.size()) throw ToolError("JSON array index " + std::to_string(i) + " out of range");
  return elements[i];
}

std::size_t JsonValue::size() const {
  if (type_ == Type::kArray) return array_.size();
  if (type_ == Type::kObject) return object_.size();
  return 0;
}

std::string readJsonInputText(const std::string& path, const std::string& what) {
  std::string text;
  std::string error;
  if (!platform::readTextFile(path, &text, &error, kMaxJsonInputBytes)) throw ToolError(what + ": " + error);
  return text;
}

JsonValue readJsonFile(const std::string& path) {
  const std::string text = readJsonInputText(path, "JSON file");
  try {
    return JsonValue::parse(text);
  } catch (const ToolError& e) {
    throw ToolError(path + ": " + e.what());
  }
}

}  // namespace fidpose::tools
