// SPDX-License-Identifier: Apache-2.0
#include "text/yaml.hpp"

#include <catch2/catch.hpp>

#include <string>

using fidpose::ParseError;
using fidpose::parseYaml;
using fidpose::StatusCode;
using fidpose::YamlLimits;
using fidpose::YamlNode;

namespace {

YamlNode parsed(const std::string& text) {
  YamlNode root;
  const ParseError e = parseYaml(text, &root);
  INFO(text << "\n--- " << e.message);
  REQUIRE(e.ok());
  return root;
}

ParseError refused(const std::string& text, const YamlLimits& limits = {}) {
  YamlNode root;
  root.text = "untouched";
  const ParseError e = parseYaml(text, &root, limits);
  INFO(text);
  REQUIRE_FALSE(e.ok());
  CHECK(e.message[0] != '\0');
  CHECK(root.text == "untouched");  // nothing already held is lost
  return e;
}

std::string message(const ParseError& e) { return e.message; }

}  // namespace

TEST_CASE("the YAML reader builds the tree with text, kinds and positions", "[text][yaml]") {
  const YamlNode root = parsed(
      "# a comment\n"
      "name: \"quoted # not a comment\"\n"
      "single: 'it''s'\n"
      "plain: some words here   # trailing comment\n"
      "empty:\n"
      "matrix: !!opencv-matrix\n"
      "  rows: 1\n"
      "  data: [ 1., -2.5e-3,\n"
      "          .5, 4 ]\n"
      "list:\n"
      "  - a\n"
      "  - [b, c]\n"
      "flow: {k: v, n: 1}\n"
      "nested:\n"
      "  deeper:\n"
      "    leaf: x\n");
  REQUIRE(root.isMapping());
  CHECK(root.entries.size() == 8);
  CHECK(root.entries[0].key == "name");  // file order
  const YamlNode* name = root.find("name");
  REQUIRE(name != nullptr);
  CHECK(name->text == "quoted # not a comment");
  CHECK(name->quoted);
  CHECK(name->line == 2);
  CHECK(name->column == 7);
  CHECK(root.find("single")->text == "it's");
  CHECK(root.find("plain")->text == "some words here");
  CHECK_FALSE(root.find("plain")->quoted);
  CHECK(root.find("empty")->isNull());
  const YamlNode* matrix = root.find("matrix");
  REQUIRE(matrix->isMapping());
  CHECK(matrix->tag == "opencv-matrix");
  CHECK(matrix->line == 6);  // a block collection under a key: the key's line
  const YamlNode* data = matrix->find("data");
  REQUIRE(data->isSequence());
  CHECK(data->flow);
  REQUIRE(data->items.size() == 4);
  CHECK(data->items[2].text == ".5");
  CHECK(data->items[2].line == 9);
  const YamlNode* list = root.find("list");
  REQUIRE(list->isSequence());
  CHECK_FALSE(list->flow);
  REQUIRE(list->items.size() == 2);
  CHECK(list->items[0].text == "a");
  CHECK(list->items[0].line == 11);
  CHECK(list->items[1].isSequence());
  const YamlNode* flow = root.find("flow");
  REQUIRE(flow->isMapping());
  CHECK(flow->flow);
  CHECK(flow->find("n")->text == "1");
  CHECK(root.find("nested")->find("deeper")->find("leaf")->text == "x");
  CHECK(root.find("missing") == nullptr);
  CHECK(list->find("a") == nullptr);  // find on a sequence
}

TEST_CASE("the YAML reader takes OpenCV's header, a directive, a BOM, CRLF and an empty document",
          "[text][yaml]") {
  SECTION("OpenCV's %YAML:1.0 header keeps every line and column") {
    const YamlNode root = parsed("%YAML:1.0\n---\nimage_width: 640\n");
    CHECK(root.find("image_width")->text == "640");
    CHECK(root.find("image_width")->line == 3);
  }
  SECTION("after a byte order mark") {
    CHECK(parsed("\xEF\xBB\xBF%YAML:1.0\n---\na: 1\n").find("a")->text == "1");
  }
  SECTION("a standard directive") { CHECK(parsed("%YAML 1.1\n---\na: 1\n").find("a")->text == "1"); }
  SECTION("CRLF line ends") {
    const YamlNode root = parsed("a: 1\r\nb: [2, 3]\r\n");
    CHECK(root.find("b")->items[1].text == "3");
    CHECK(root.find("b")->line == 2);
  }
  SECTION("a document end marker") { CHECK(parsed("---\na: 1\n...\n").find("a")->text == "1"); }
  SECTION("empty input and comments only are an empty document") {
    CHECK(parsed("").isNull());
    CHECK(parsed("# nothing\n\n").isNull());
  }
}

TEST_CASE("the YAML reader has one byte rule for every file: a leading BOM skipped, a NUL refused",
          "[text][yaml]") {
  const std::string bom = "\xEF\xBB\xBF";
  SECTION("a leading byte order mark leaves every line and column where it is without it") {
    const std::string text = "a: 1\nb: [2, 3]\n";
    const YamlNode plain = parsed(text);
    const YamlNode marked = parsed(bom + text);
    REQUIRE(marked.entries.size() == 2);
    CHECK(marked.entries[0].key == "a");  // the mark is not part of the first key
    CHECK(marked.entries[0].column == plain.entries[0].column);
    CHECK(marked.find("b")->items[1].column == plain.find("b")->items[1].column);
    CHECK(marked.find("b")->line == 2);
  }
  SECTION("an error on the first line after a byte order mark is placed as without it") {
    const std::string text = std::string("a: \x01\n");
    const ParseError without = refused(text);
    const ParseError with = refused(bom + text);
    CHECK(with.line == 1);
    CHECK(with.column == without.column);
    CHECK(with.column == 4);
    CHECK(refused(bom + "a: [1\n").column == refused("a: [1\n").column);
  }
  SECTION("a byte order mark anywhere else is refused at its place") {
    const ParseError second = refused(bom + bom + "a: 1\n");
    CHECK(second.line == 1);
    CHECK(second.column == 1);
    CHECK(message(second).find("byte order mark") != std::string::npos);
    const ParseError inside = refused("a: 1\nb: x" + bom + "y\n");
    CHECK(inside.line == 2);
    CHECK(inside.column == 5);
    const std::string utf16le(
        "\xFF\xFE"
        "a\0:\0",
        6);  // UTF-16 LE: its NULs are not what is named
    CHECK(message(refused(utf16le)).find("UTF-16") != std::string::npos);
    CHECK(message(refused("\xFE\xFF"
                          "a: 1\n"))
              .find("UTF-16") != std::string::npos);
  }
  SECTION("a NUL byte anywhere is refused with its line and column") {
    const ParseError in_value = refused(std::string("a: 1\nname: ab\0cd\n", 18));
    CHECK(message(in_value) == "a NUL byte (line 2, column 9)");
    CHECK(in_value.line == 2);
    CHECK(in_value.column == 9);
    const ParseError in_comment = refused(std::string("a: 1 # x\0 y\nb: 2\n", 18));
    CHECK(in_comment.line == 1);
    CHECK(in_comment.column == 9);
    const ParseError at_end = refused(std::string("a: 1\r\nb: 2\r\n\0", 13));
    CHECK(at_end.line == 3);
    CHECK(at_end.column == 1);
    // The first bad byte is named: invalid UTF-8 or a control character before the NUL comes first.
    const ParseError binary = refused(std::string("\x89PNG\r\n\x1a\n\0\0", 10));
    CHECK(binary.line == 1);
    CHECK(binary.column == 1);
    const ParseError control = refused(std::string("a: \x01\nb: \0\n", 10));
    CHECK(control.line == 1);
    CHECK(control.column == 4);
    CHECK(message(control).find("NUL") == std::string::npos);
    const ParseError after_bom = refused(bom + std::string("\xC3\xA9: \0", 5));
    CHECK(after_bom.line == 1);
    CHECK(after_bom.column == 4);  // characters, not bytes, and the mark is not one
  }
}

TEST_CASE("the YAML reader refuses with line and column what the files may not hold", "[text][yaml]") {
  SECTION("duplicate keys, at any depth") {
    const ParseError e = refused("a: 1\nb: 2\na: 3\n");
    CHECK(message(e) == "a: duplicate key 'a' (line 3, column 1)");
    CHECK(std::string(e.path) == "a");
    CHECK(e.line == 3);
    CHECK(e.column == 1);
    const ParseError nested = refused("m:\n  x: 1\n  x: 2\n");
    CHECK(nested.line == 3);
    CHECK(std::string(nested.path) == "m.x");
    CHECK(refused("m: {x: 1, x: 2}\n").line == 1);
  }
  SECTION("anchors, aliases and tags on scalars or sequences") {
    CHECK(message(refused("a: &x 1\nb: *x\n")).find("anchors") != std::string::npos);
    CHECK(message(refused("a: [1]\nb: *x\n")).find("aliases") != std::string::npos);
    CHECK(message(refused("a: !!str 5\n")).find("tags on scalars") != std::string::npos);
    CHECK(message(refused("a: !!seq [5]\n")).find("tags on sequences") != std::string::npos);
  }
  SECTION("keys that are not scalars") {
    CHECK(message(refused("? [a, b]\n: 1\n")).find("a key must be a scalar") != std::string::npos);
  }
  SECTION("a second document") {
    const ParseError e = refused("a: 1\n---\nb: 2\n");
    CHECK(message(e).find("a second document") != std::string::npos);
    CHECK(e.line == 2);
  }
  SECTION("what libyaml refuses: tabs as indentation, bad structure, control characters, bad UTF-8") {
    CHECK(refused("a:\n\tb: 2\n").line == 2);
    CHECK(refused("a: 1\n  b: 2\n").line == 2);
    CHECK(refused("data: [1, 2,\n  3\n").code == StatusCode::kParseError);
    CHECK(refused("a: \"unterminated\n").line >= 1);
    CHECK(refused(std::string("a: 1\nb: \x01\n", 10)).line == 2);
    CHECK(refused(std::string("a: 1\0b", 6)).code == StatusCode::kParseError);
    CHECK(refused("a: \xC3\x28\n").code == StatusCode::kParseError);
  }
  SECTION("size, depth and node count are bounded") {
    YamlLimits small;
    small.max_bytes = 16;
    CHECK(refused("a: 0123456789abcdef\n", small).code == StatusCode::kCapacityExceeded);
    YamlLimits shallow;
    shallow.max_depth = 3;
    CHECK(parseYaml("a: {b: [1]}\n", nullptr, shallow).ok());
    const ParseError deep = refused("a: {b: [[1]]}\n", shallow);
    CHECK(deep.code == StatusCode::kCapacityExceeded);
    CHECK(message(deep).find("nested deeper than 3") != std::string::npos);
    CHECK(refused(std::string(100000, '[')).code == StatusCode::kCapacityExceeded);  // default depth
    YamlLimits few;
    few.max_nodes = 5;
    CHECK(parseYaml("[1, 2, 3, 4]\n", nullptr, few).ok());
    CHECK(refused("[1, 2, 3, 4, 5]\n", few).code == StatusCode::kCapacityExceeded);
  }
  SECTION("every prefix of a valid file fails cleanly or reads") {
    const std::string text =
        "%YAML:1.0\n---\nm: !!opencv-matrix\n  rows: 1\n  data: [1, 'two', \"3\"]\nl:\n  - x\n";
    for (std::size_t n = 0; n <= text.size(); ++n) {
      YamlNode root;
      const ParseError e = parseYaml(text.substr(0, n), &root);
      if (!e.ok()) CHECK(e.message[0] != '\0');
    }
  }
}
