// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <string>

#include "text/utf8.hpp"
#include "text/yaml.hpp"

using fidpose::parseDecimal;
using fidpose::parseInteger;

TEST_CASE("one number rule: decimal, finite, no leading zeros", "[text][numbers]") {
  double v = 0.0;
  SECTION("what OpenCV, ROS and people write") {
    CHECK(parseDecimal("6.2197814941406250e+02", &v));
    CHECK(v == 6.2197814941406250e+02);
    CHECK(parseDecimal("0.", &v));
    CHECK(v == 0.0);
    CHECK(parseDecimal("-.5", &v));
    CHECK(v == -0.5);
    CHECK(parseDecimal("+3", &v));
    CHECK(v == 3.0);
    CHECK(parseDecimal("1E-3", &v));
    CHECK(v == 1e-3);
    CHECK(parseDecimal("0", &v));
    CHECK(parseDecimal("-0.25", &v));
    CHECK(v == -0.25);
    CHECK(parseDecimal("0.1", &v));
    CHECK(v == 0.1);  // correctly rounded, as the writer's shortest digits need
    CHECK(parseDecimal("1.7976931348623157e308", &v));
    CHECK(v == std::numeric_limits<double>::max());
  }
  SECTION("refused, and the value untouched") {
    for (const char* bad :
         {"",         "-",     "+",      ".",      "e5",    "1e",   "1e+",  "1.2.3", "1,5", " 1",
          "1 ",       "0x1A",  "007",    "-01.5",  ".nan",  ".NaN", ".inf", "-.Inf", "nan", "inf",
          "infinity", "1e999", "-1e999", "1e-999", "1_000", "one",  "0b1",  "1d",    "--1", "+-1"}) {
      v = 42.0;
      INFO(bad);
      CHECK_FALSE(parseDecimal(bad, &v));
      CHECK(v == 42.0);
    }
  }
}

TEST_CASE("integers: decimal digits in the int64 range", "[text][numbers]") {
  std::int64_t i = 0;
  CHECK(parseInteger("640", &i));
  CHECK(i == 640);
  CHECK(parseInteger("-3", &i));
  CHECK(i == -3);
  CHECK(parseInteger("+7", &i));
  CHECK(i == 7);
  CHECK(parseInteger("0", &i));
  CHECK(i == 0);
  CHECK(parseInteger("9223372036854775807", &i));
  CHECK(i == std::numeric_limits<std::int64_t>::max());
  CHECK(parseInteger("-9223372036854775808", &i));
  CHECK(i == std::numeric_limits<std::int64_t>::min());
  for (const char* bad : {"", "-", "1.0", "1e3", "007", "0x10", "9223372036854775808", "-9223372036854775809",
                          " 1", "1 ", "1_000", "two"}) {
    i = 42;
    INFO(bad);
    CHECK_FALSE(parseInteger(bad, &i));
    CHECK(i == 42);
  }
}

TEST_CASE("scalars convert only when plain", "[text][numbers]") {
  fidpose::YamlNode root;
  REQUIRE(fidpose::parseYaml("a: 1.5\nb: \"1.5\"\nc: true\nd: 'true'\ne: True\nf: [1]\n", &root).ok());
  double v = 0.0;
  CHECK(fidpose::scalarToDouble(*root.find("a"), &v));
  CHECK(v == 1.5);
  CHECK_FALSE(fidpose::scalarToDouble(*root.find("b"), &v));
  bool flag = false;
  CHECK(fidpose::scalarToBool(*root.find("c"), &flag));
  CHECK(flag);
  CHECK_FALSE(fidpose::scalarToBool(*root.find("d"), &flag));
  CHECK_FALSE(fidpose::scalarToBool(*root.find("e"), &flag));
  std::int64_t i = 0;
  CHECK_FALSE(fidpose::scalarToInt(*root.find("f"), &i));
}

TEST_CASE("a UTF-8 prefix never cuts a character", "[text][utf8]") {
  using fidpose::utf8Prefix;
  CHECK(utf8Prefix("abc", 5) == "abc");
  CHECK(utf8Prefix("abcdef", 3) == "abc");
  const std::string e_acute = "caf\xC3\xA9";  // "café": the é is two bytes
  CHECK(utf8Prefix(e_acute, 4) == "caf");
  CHECK(utf8Prefix(e_acute, 5) == e_acute);
  const std::string euro = "\xE2\x82\xAC\xE2\x82\xAC";  // two three-byte characters
  CHECK(utf8Prefix(euro, 5) == "\xE2\x82\xAC");
  CHECK(utf8Prefix(euro, 2).empty());
  CHECK(utf8Prefix("", 0).empty());
}
