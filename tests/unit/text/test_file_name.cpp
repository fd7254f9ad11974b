// SPDX-License-Identifier: Apache-2.0
// The UTF-8 checks and the rule for names that become file names (text/utf8.hpp, text/file_name.hpp).
#include <catch2/catch.hpp>

#include <string>

#include "text/file_name.hpp"
#include "text/utf8.hpp"

using fidpose::fileNameProblem;
using fidpose::printableUtf8;
using fidpose::validUtf8;

TEST_CASE("validUtf8 takes well-formed UTF-8 only", "[text][utf8]") {
  CHECK(validUtf8(""));
  CHECK(validUtf8("target-1"));
  CHECK(validUtf8("\xc3\xa9tage \xe2\x82\xac \xf0\x9f\x9b\xb0"));  // é, €, a satellite
  CHECK_FALSE(validUtf8("\xff"));
  CHECK_FALSE(validUtf8("a\x80"));                     // stray continuation byte
  CHECK_FALSE(validUtf8("\xc3"));                      // cut character
  CHECK_FALSE(validUtf8("\xc0\xaf"));                  // overlong '/'
  CHECK_FALSE(validUtf8("\xed\xa0\x80"));              // a surrogate
  CHECK_FALSE(validUtf8("\xf4\x90\x80\x80"));          // above U+10FFFF
  CHECK(validUtf8(std::string("a\0b", 3)));            // NUL is well-formed ...
  CHECK_FALSE(printableUtf8(std::string("a\0b", 3)));  // ... but not printable
}

TEST_CASE("printableUtf8 refuses control characters and separators", "[text][utf8]") {
  CHECK(printableUtf8("Stewart platform, 14 markers"));
  CHECK_FALSE(printableUtf8("a\tb"));
  CHECK_FALSE(printableUtf8("a\x7f"));
  CHECK_FALSE(printableUtf8("a\xc2\x85"));      // NEL, a C1 control
  CHECK_FALSE(printableUtf8("a\xe2\x80\xa8"));  // U+2028
  CHECK_FALSE(printableUtf8("\xef\xbf\xbf"));   // U+FFFF
}

TEST_CASE("a name that becomes a file name is one plain component", "[text][file_name]") {
  CHECK(fileNameProblem("target") == nullptr);
  CHECK(fileNameProblem("cube-2_A.v3") == nullptr);
  CHECK(fileNameProblem("\xc3\xa9tage") == nullptr);
  CHECK(fileNameProblem(std::string(128, 'a')) == nullptr);
  const std::string refused[] = {"",
                                 ".",
                                 "..",
                                 ".hidden",
                                 "../../../x",
                                 "/tmp/x",
                                 "a/b",
                                 "a\\b",
                                 "a\nb",
                                 "a\x01",
                                 "\xff",
                                 std::string("a\0b", 3),
                                 std::string(129, 'a')};
  for (const std::string& name : refused) {
    INFO("name '" << name << "'");
    CHECK(fileNameProblem(name) != nullptr);
  }
  CHECK(std::string(fileNameProblem("../x")) == "starts with a dot");
  CHECK(std::string(fileNameProblem("a/../x")) == "holds a '/'");
  CHECK(std::string(fileNameProblem("a\x01")) == "holds a control character");
}
