// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fidpose::tools {

/// Writes one compact JSON value into a string (used for JSON-lines output). Commas are placed
/// automatically; keys and values are written in call order.
///
///     JsonWriter w;
///     w.beginObject().key("id").number(7).key("xy").beginArray().number(1.5, 4).endArray().endObject();
///     w.str();  // {"id": 7, "xy": [1.5000]}
class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  /// The key of the next member of the current object.
  JsonWriter& key(std::string_view name);
  JsonWriter& string(std::string_view text);
  JsonWriter& number(long long value);
  JsonWriter& number(int value) { return number(static_cast<long long>(value)); }
  /// A number with `decimals` digits after the point (fixed notation); non-finite values become null.
  JsonWriter& number(double value, int decimals);
  /// A number with `digits` significant digits (shortest of fixed and exponent notation, e.g. 1.25e-07),
  /// for values whose scale varies (covariances); non-finite values become null.
  JsonWriter& numberSignificant(double value, int digits);
  JsonWriter& boolean(bool value);
  JsonWriter& null();

  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  void beforeValue();

  std::string out_;
  std::vector<bool> first_in_scope_;  ///< one entry per open object/array
  bool after_key_ = false;
};

/// `text` as a JSON string literal, quotes included: '"' and '\\' escaped, control characters (C0 and
/// DEL) escaped as \n, \t, \r or \uXXXX, well-formed UTF-8 kept, and every byte that is not part of a
/// well-formed UTF-8 character (a file name's raw bytes) replaced by U+FFFD, so that the output is always
/// valid JSON in UTF-8. percentEncoded() keeps such bytes recoverable.
std::string jsonQuote(std::string_view text);

/// `text` with every byte outside printable ASCII (0x21..0x7E), and '%' itself, written as %HH (upper
/// case hex): the exact bytes of a file name that is not valid UTF-8, in plain ASCII.
std::string percentEncoded(std::string_view text);

}  // namespace fidpose::tools
