// SPDX-License-Identifier: Apache-2.0
// The tools' JSON reader: values as JSON defines them, and the inputs it refuses beyond JSON's grammar.
#include <catch2/catch.hpp>

#include <string>

#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/json_value.hpp"

using fidpose::tools::JsonValue;
using fidpose::tools::ToolError;

namespace {

std::string refusal(const std::string& text) {
  try {
    (void)JsonValue::parse(text);
  } catch (const ToolError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("JSON values read as written", "[tools][json]") {
  const JsonValue v = JsonValue::parse(
      R"( {"a": [1, -2.5e3, true, false, null], "s": "x\u00e9\ud83d\ude00\n", "o": {"k": 18446744073709551615}} )");
  REQUIRE(v.isObject());
  REQUIRE(v["a"].size() == 5);
  CHECK(v["a"][0].asInt() == 1);
  CHECK(v["a"][1].asNumber() == -2500.0);
  CHECK(v["a"][2].asBool());
  CHECK_FALSE(v["a"][3].asBool());
  CHECK(v["a"][4].isNull());
  CHECK(v["s"].asString() == "x\xc3\xa9\xf0\x9f\x98\x80\n");
  CHECK(v["o"]["k"].asNumber() == Approx(1.8446744073709552e19));
  CHECK(JsonValue::parse("[]").size() == 0);
  CHECK(JsonValue::parse("{}").size() == 0);
  CHECK(JsonValue::parse("\"\"").asString().empty());
  CHECK(JsonValue::parse("1e308").asNumber() == 1e308);
  CHECK(JsonValue::parse("-0").asNumber() == 0.0);
}

TEST_CASE("JSON that does not fit or repeats itself is refused with a reason", "[tools][json]") {
  SECTION("a number past a double's range") {
    CHECK_THAT(refusal("1e999"), Catch::Contains("1e999") || Catch::Contains("out of range"));
    CHECK_THAT(refusal("[0, -1e400]"), Catch::Contains("invalid JSON"));
    CHECK_THAT(refusal(R"({"t": 1e309})"), Catch::Contains("invalid JSON"));
  }
  SECTION("a member name repeated in one object") {
    CHECK_THAT(refusal(R"({"a": 1, "b": 2, "a": 3})"), Catch::Contains("\"a\" appears twice"));
    CHECK_THAT(refusal(R"({"x": {"a": 1, "a": 1}})"), Catch::Contains("appears twice"));
    // The same name in two objects is fine.
    CHECK(refusal(R"([{"a": 1}, {"a": 2}, {"o": {"a": 3}, "a": 4}])").empty());
  }
  SECTION("an unpaired UTF-16 surrogate") {
    CHECK_THAT(refusal(R"("\ud800")"), Catch::Contains("surrogate"));
    CHECK_THAT(refusal(R"("\ud800x")"), Catch::Contains("surrogate"));
    CHECK_THAT(refusal(R"("\udc00")"), Catch::Contains("surrogate"));
    CHECK_THAT(refusal(R"("\ud800\u0041")"), Catch::Contains("surrogate"));
  }
  SECTION("bytes that are not UTF-8") {
    CHECK_THAT(refusal("\"\xff\""), Catch::Contains("invalid JSON"));
    CHECK_THAT(refusal("\"\xc3\""), Catch::Contains("invalid JSON"));
  }
  SECTION("grammar, with the byte where it breaks") {
    CHECK_THAT(refusal(R"({"a": 1,})"), Catch::Contains("invalid JSON at byte 8"));
    CHECK_THAT(refusal("[1] 2"), Catch::Contains("invalid JSON at byte"));
    CHECK_THAT(refusal("\"a\tb\""), Catch::Contains("invalid JSON"));
    CHECK_THAT(refusal("01"), Catch::Contains("invalid JSON"));
    CHECK_THAT(refusal("NaN"), Catch::Contains("invalid JSON"));
    CHECK_THAT(refusal(""), Catch::Contains("invalid JSON"));
  }
  SECTION("nesting past 200 levels") {
    CHECK(refusal(std::string(200, '[') + std::string(200, ']')).empty());
    CHECK_THAT(refusal(std::string(201, '[') + std::string(201, ']')), Catch::Contains("nested deeper"));
    CHECK_THAT(refusal(std::string(100000, '[')), Catch::Contains("nested deeper"));
  }
}
