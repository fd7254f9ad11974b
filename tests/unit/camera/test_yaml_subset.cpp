// SPDX-License-Identifier: Apache-2.0
#include "camera/yaml_subset.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using fidpose::ReadError;
using fidpose::YamlDocument;
using fidpose::YamlItem;
using fidpose::YamlKind;
using fidpose::YamlNode;
using fidpose::YamlSequenceReader;

namespace {

/// Documents are large (fixed capacity): keep them off the test's stack.
std::unique_ptr<YamlDocument> newDocument() { return std::make_unique<YamlDocument>(); }

std::vector<std::string> items(const YamlDocument& doc, const YamlNode& seq) {
  std::vector<std::string> out;
  YamlSequenceReader reader(doc, seq);
  YamlItem item;
  while (reader.next(&item)) out.emplace_back(item.text);
  return out;
}

std::string parseFailure(const std::string& text, int* line = nullptr) {
  auto doc = newDocument();
  const ReadError e = doc->parse(text);
  REQUIRE_FALSE(e.ok());
  CHECK(e.code == fidpose::StatusCode::kParseError);
  if (line != nullptr) *line = e.line;
  return e.message;
}

}  // namespace

TEST_CASE("the YAML subset reads mappings, sequences, tags and comments", "[camera][yaml]") {
  const std::string text =
      "%YAML:1.0\n"
      "---\n"
      "# a comment\n"
      "name: \"quoted # not a comment\"  # a comment\n"
      "single: 'it''s'\n"
      "plain: some words here\n"
      "empty:\n"
      "matrix: !!opencv-matrix\n"
      "   rows: 2\n"
      "   data: [ 1., -2.5e-3,  # a comment inside\n"
      "       .Nan, 4, ]\n"
      "list:\n"
      "- a\n"
      "- [1, 2]\n"
      "nested:\n"
      "  deeper:\n"
      "    leaf: x\r\n"
      "  list:\n"
      "    - 1\n"
      "    - \"two\"\n";
  auto doc = newDocument();
  const ReadError e = doc->parse(text);
  INFO(e.message);
  REQUIRE(e.ok());
  const YamlNode& root = doc->root();
  const YamlNode* name = doc->find(root, "name");
  REQUIRE(name != nullptr);
  CHECK(name->text == "quoted # not a comment");
  CHECK(name->quoted);
  CHECK(name->line == 4);
  CHECK(doc->find(root, "single")->text == "it''s");
  CHECK(doc->find(root, "plain")->text == "some words here");
  CHECK(doc->find(root, "empty")->kind == YamlKind::kNull);
  const YamlNode* matrix = doc->find(root, "matrix");
  REQUIRE(matrix != nullptr);
  CHECK(matrix->kind == YamlKind::kMapping);
  CHECK(matrix->tag == "opencv-matrix");
  const YamlNode* data = doc->find(*matrix, "data");
  REQUIRE(data != nullptr);
  CHECK(data->kind == YamlKind::kSequence);
  CHECK(data->flow);
  CHECK(data->item_count == 4);
  CHECK(items(*doc, *data) == std::vector<std::string>{"1.", "-2.5e-3", ".Nan", "4"});
  const YamlNode* list = doc->find(root, "list");
  REQUIRE(list != nullptr);
  CHECK(list->kind == YamlKind::kSequence);
  CHECK_FALSE(list->flow);
  CHECK(list->item_count == 2);
  YamlSequenceReader reader(*doc, *list);
  YamlItem item;
  REQUIRE(reader.next(&item));
  CHECK(item.text == "a");
  CHECK(item.line == 13);
  REQUIRE(reader.next(&item));
  CHECK(item.nested);
  CHECK_FALSE(reader.next(&item));
  const YamlNode* nested = doc->find(root, "nested");
  REQUIRE(nested != nullptr);
  CHECK(doc->find(*doc->find(*nested, "deeper"), "leaf")->text == "x");
  CHECK(items(*doc, *doc->find(*nested, "list")) == std::vector<std::string>{"1", "two"});
  CHECK(doc->find(root, "missing") == nullptr);
}

TEST_CASE("the YAML subset refuses what it does not support, naming line and key", "[camera][yaml]") {
  int line = 0;
  SECTION("tabs, duplicates and indentation") {
    CHECK(parseFailure("a: 1\n\tb: 2\n", &line).find("tab in indentation") != std::string::npos);
    CHECK(line == 2);
    CHECK(parseFailure("a: 1\nb: 2\na: 3\n", &line) == "line 3: duplicate key 'a' (first at line 1)");
    CHECK(parseFailure("m:\n  a: 1\n  a: 2\n") == "line 3: m: duplicate key 'a' (first at line 2)");
    CHECK(parseFailure("a: 1\n  b: 2\n", &line).find("unexpected indentation") != std::string::npos);
    CHECK(line == 2);
    CHECK(parseFailure("m:\n    a: 1\n  b: 2\n", &line).find("unexpected indentation") != std::string::npos);
  }
  SECTION("truncated and malformed flow sequences") {
    CHECK(parseFailure("m:\n  data: [1, 2,\n     3\n", &line) ==
          "line 3: m.data: the '[' opened at line 2 is not closed (end of input)");
    CHECK(parseFailure("data: [1 2\n 3]\n").find("expected ',' or ']'") != std::string::npos);
    CHECK(parseFailure("data: [1,, 2]\n").find("data: empty item") != std::string::npos);
    CHECK(parseFailure("data: [1, 2] x\n").find("unexpected text after ']'") != std::string::npos);
    CHECK(parseFailure("data: [1, {a: 2}]\n").find("flow mappings") != std::string::npos);
    CHECK(parseFailure("data: [\"abc, 2]\n").find("unterminated string") != std::string::npos);
  }
  SECTION("unsupported YAML features") {
    CHECK(parseFailure("a: {b: 1}\n").find("flow mappings") != std::string::npos);
    CHECK(parseFailure("a: |\n  text\n").find("block scalars") != std::string::npos);
    CHECK(parseFailure("a: &x 1\n").find("anchors") != std::string::npos);
    CHECK(parseFailure("a: !local 1\n").find("'!!' tags") != std::string::npos);
    CHECK(parseFailure("a: b: c\n").find("second ':'") != std::string::npos);
    CHECK(parseFailure("a: \"x\\ty\"\n").find("escape sequences") != std::string::npos);
    CHECK(parseFailure("a: 1\n---\nb: 2\n").find("second document") != std::string::npos);
    CHECK(parseFailure("%TAG ! x\na: 1\n").find("unsupported directive") != std::string::npos);
    CHECK(parseFailure("- 1\n- 2\n").find("where a key was expected") != std::string::npos);
    CHECK(parseFailure("just text\n").find("expected 'key: value'") != std::string::npos);
    CHECK(parseFailure("a:1\n").find("expected 'key: value'") != std::string::npos);
  }
  SECTION("empty, binary and truncated input") {
    CHECK(parseFailure("").find("no 'key: value' lines") != std::string::npos);
    CHECK(parseFailure("%YAML:1.0\n# only a comment\n").find("no 'key: value' lines") != std::string::npos);
    CHECK(parseFailure(std::string("a: 1\nb: \x01\n", 10), &line).find("control character 0x01") !=
          std::string::npos);
    CHECK(line == 2);
    CHECK(parseFailure(std::string("a: 1\0b", 6)).find("control character 0x00") != std::string::npos);
    CHECK(parseFailure("a: \"unterminated\n").find("unterminated string") != std::string::npos);
  }
  SECTION("capacity and depth are bounded") {
    std::string many;
    for (int i = 0; i < YamlDocument::kMaxNodes + 5; ++i) {
      many += 'k';
      many += std::to_string(i);
      many += ": 1\n";
    }
    CHECK(parseFailure(many).find("fixed capacity") != std::string::npos);
    std::string deep;
    for (int i = 0; i < 20; ++i) deep += std::string(2 * i, ' ') + "k:\n";
    deep += std::string(40, ' ') + "leaf: 1\n";
    CHECK(parseFailure(deep).find("nested too deeply") != std::string::npos);
    CHECK(
        parseFailure("a: " + std::string(20, '[') + std::string(20, ']') + "\n").find("nested too deeply") !=
        std::string::npos);
  }
}

TEST_CASE("YAML numbers and integers are parsed strictly", "[camera][yaml]") {
  double v = 0.0;
  CHECK(fidpose::parseYamlNumber("6.2197814941406250e+02", &v));
  CHECK(v == 621.97814941406250);
  CHECK(fidpose::parseYamlNumber("0.", &v));
  CHECK(v == 0.0);
  CHECK(fidpose::parseYamlNumber("-.5", &v));
  CHECK(v == -0.5);
  CHECK(fidpose::parseYamlNumber("+3", &v));
  CHECK(v == 3.0);
  CHECK(fidpose::parseYamlNumber(".Nan", &v));
  CHECK(std::isnan(v));
  CHECK(fidpose::parseYamlNumber("-.Inf", &v));
  CHECK(v == -HUGE_VAL);
  for (const char* bad : {"", "abc", "1.0x", "1,0", "--1", "+-1", "0x10", "inf", "nan", "1 2", "."}) {
    INFO(bad);
    CHECK_FALSE(fidpose::parseYamlNumber(bad, &v));
  }
  long long i = 0;
  CHECK(fidpose::parseYamlInteger("640", &i));
  CHECK(i == 640);
  CHECK(fidpose::parseYamlInteger("-3", &i));
  CHECK(i == -3);
  for (const char* bad : {"", "6.4", "64a", "++1", "99999999999999999999999"}) {
    INFO(bad);
    CHECK_FALSE(fidpose::parseYamlInteger(bad, &i));
  }
}
