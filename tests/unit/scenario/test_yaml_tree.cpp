// SPDX-License-Identifier: Apache-2.0
// The scene-file YAML reader: each construct of the subset to the expected tree (with positions), each
// refusal with its message and position, the number helpers, and random mutations that never crash.

#include "scenario/yaml_tree.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace fidpose::scenario {
namespace {

// A compact rendering of a tree: ~ null, plain text, 'quoted', [a, b], {k: v}; with `at`, every node is
// followed by @line:column.
std::string dump(const YamlNode& node, bool at = false) {
  std::string s;
  switch (node.kind) {
    case YamlNode::Kind::kNull: s = "~"; break;
    case YamlNode::Kind::kScalar: s = node.quoted ? "'" + node.text + "'" : node.text; break;
    case YamlNode::Kind::kSequence:
      s = "[";
      for (std::size_t i = 0; i < node.items.size(); ++i) s += (i ? ", " : "") + dump(node.items[i], at);
      s += "]";
      break;
    case YamlNode::Kind::kMapping:
      s = "{";
      for (std::size_t i = 0; i < node.entries.size(); ++i) {
        const YamlEntry& e = node.entries[i];
        s += (i ? ", " : "") + (e.key_quoted ? "'" + e.key + "'" : e.key) + ": " + dump(e.value, at);
      }
      s += "}";
      break;
  }
  if (at) s += "@" + std::to_string(node.line) + ":" + std::to_string(node.column);
  return s;
}

YamlNode parsed(const std::string& text) {
  YamlNode root;
  const YamlError error = parseYaml(text, &root);
  INFO(text);
  INFO(error.toString());
  REQUIRE(error.ok());
  return root;
}

std::string tree(const std::string& text, bool at = false) { return dump(parsed(text), at); }

}  // namespace

TEST_CASE("block mappings nest by indentation", "[scenario]") {
  const std::string text =
      "camera:\n"
      "  model: pinhole\n"
      "  size:\n"
      "    width: 640   # pixels\n"
      "    height: 480\n"
      "\n"
      "# a comment line\n"
      "seed: 7\n";
  CHECK(tree(text) == "{camera: {model: pinhole, size: {width: 640, height: 480}}, seed: 7}");
  CHECK(
      tree(text, true) ==
      "{camera: {model: pinhole@2:10, size: {width: 640@4:12, height: 480@5:13}@4:5}@2:3, seed: 7@8:7}@1:1");
  const YamlNode root = parsed(text);
  REQUIRE(root.entries.size() == 2);
  CHECK(root.entries[1].key == "seed");
  CHECK(root.entries[1].line == 8);
  CHECK(root.entries[1].column == 1);
  const YamlNode* size = root.find("camera")->find("size");
  REQUIRE(size != nullptr);
  CHECK(size->isMapping());
  CHECK_FALSE(size->flow);
  CHECK(size->find("height")->text == "480");
  CHECK(size->find("depth") == nullptr);
  CHECK(root.find("seed")->find("x") == nullptr);
  CHECK(tree("a.b-c_d: 1\n_x: 2\n") == "{a.b-c_d: 1, _x: 2}");
}

TEST_CASE("block sequences hold scalars flow collections and mappings", "[scenario]") {
  const std::string text =
      "- plain\n"
      "- [1, 2]\n"
      "- name: a\n"
      "  size: 2\n"
      "-\n"
      "  name: b\n"
      "- - x\n"
      "  - y\n"
      "-\n"
      "- \"q\"\n";
  CHECK(tree(text) == "[plain, [1, 2], {name: a, size: 2}, {name: b}, [x, y], ~, 'q']");
  CHECK(tree(text, true) ==
        "[plain@1:3, [1@2:4, 2@2:7]@2:3, {name: a@3:9, size: 2@4:9}@3:3, {name: b@6:9}@6:3, "
        "[x@7:5, y@8:5]@7:3, ~@9:2, 'q'@10:3]@1:1");
  CHECK(tree("-   name: a\n    id: 1\n") == "[{name: a, id: 1}]");
  CHECK(tree("- a:\n    b: 1\n  c: 2\n") == "[{a: {b: 1}, c: 2}]");
  CHECK(tree("- a:\n  - x\n  c: 2\n") == "[{a: [x], c: 2}]");
}

TEST_CASE("a sequence under a key may be indented or at the key's indentation", "[scenario]") {
  const std::string indented =
      "targets:\n"
      "  - name: a\n"
      "    markers: [1, 2]\n"
      "  - name: b\n"
      "after: 1\n";
  const std::string level =
      "targets:\n"
      "- name: a\n"
      "  markers: [1, 2]\n"
      "- name: b\n"
      "after: 1\n";
  const std::string expected = "{targets: [{name: a, markers: [1, 2]}, {name: b}], after: 1}";
  CHECK(tree(indented) == expected);
  CHECK(tree(level) == expected);
  CHECK(parsed(indented).find("targets")->column == 3);
  CHECK(parsed(level).find("targets")->column == 1);
  CHECK(tree("a:\n  b:\n  - 1\n  c: 2\n") == "{a: {b: [1], c: 2}}");
}

TEST_CASE("flow collections nest span lines and hold comments", "[scenario]") {
  CHECK(tree("p: {a: 1, b: [1, 2]}\n", true) == "{p: {a: 1@1:8, b: [1@1:15, 2@1:18]@1:14}@1:4}@1:1");
  const std::string text =
      "poses: [\n"
      "  [0, 0.1, 2],   # first\n"
      "  # a comment between items\n"
      "  [[1, 2], [3, []]],\n"
      "  {},\n"
      "]\n"
      "next: x\n";
  CHECK(tree(text) == "{poses: [[0, 0.1, 2], [[1, 2], [3, []]], {}], next: x}");
  const YamlNode root = parsed(text);
  CHECK(root.find("poses")->flow);
  CHECK(root.find("poses")->items[1].line == 4);
  CHECK(root.find("poses")->items[1].column == 3);
  CHECK(tree("m: {\n  a: 1,\n  b:\n    2, c: , d:,\n}\n") == "{m: {a: 1, b: 2, c: ~, d: ~}}");
  CHECK(tree("a: [x y, z]\n") == "{a: [x y, z]}");
  CHECK(tree("a: {k: [a, {b: c}],}\n") == "{a: {k: [a, {b: c}]}}");
  CHECK(tree("a: [-1, +2, .5, a:b, http://x]\n") == "{a: [-1, +2, .5, a:b, http://x]}");
}

TEST_CASE("flow inside block inside flow nests to any depth within the cap", "[scenario]") {
  const std::string text =
      "targets:\n"
      "  - name: box\n"
      "    faces: [{id: 1, corners: [[0, 0], [1, 0]]}, {id: 2, corners: []}]\n"
      "    box: {size: [0.1, 0.2, 0.3], markers: {per_face: 4}}\n";
  CHECK(tree(text) ==
        "{targets: [{name: box, faces: [{id: 1, corners: [[0, 0], [1, 0]]}, {id: 2, corners: []}], "
        "box: {size: [0.1, 0.2, 0.3], markers: {per_face: 4}}}]}");
  std::string deep;
  for (int i = 0; i < kYamlMaxDepth; ++i) deep += "[";
  deep += "1";
  for (int i = 0; i < kYamlMaxDepth; ++i) deep += "]";
  const YamlNode root = parsed(deep);
  const YamlNode* n = &root;
  int levels = 0;
  while (n->isSequence()) {
    ++levels;
    n = &n->items.at(0);
  }
  CHECK(levels == kYamlMaxDepth);
  CHECK(n->text == "1");
}

TEST_CASE("quoted keys and scalars decode their escapes", "[scenario]") {
  const YamlNode root = parsed(
      "\"a key\": \"tab\\there \\\"q\\\" back\\\\slash \\/ nl\\n\"\n"
      "'single key': 'it''s # not a comment'\n"
      "u: \"\\u00e9\\u20AC\\u0041\"\n"
      "empty: \"\"\n"
      "json: {\"x\":1, 'y': \"2\"}\n"
      "plain: 12\n");
  REQUIRE(root.entries.size() == 6);
  CHECK(root.entries[0].key == "a key");
  CHECK(root.entries[0].key_quoted);
  CHECK(root.entries[0].value.text == "tab\there \"q\" back\\slash / nl\n");
  CHECK(root.entries[0].value.quoted);
  CHECK(root.entries[1].key == "single key");
  CHECK(root.find("single key")->text == "it's # not a comment");
  CHECK(root.find("u")->text ==
        "\xC3\xA9\xE2\x82\xAC"
        "A");
  CHECK(root.find("empty")->isScalar());
  CHECK(root.find("empty")->text.empty());
  CHECK(dump(*root.find("json")) == "{'x': 1, 'y': '2'}");
  CHECK_FALSE(root.find("plain")->quoted);
  CHECK(root.find("plain")->text == "12");
}

TEST_CASE("plain scalars end at comments and keep their text", "[scenario]") {
  CHECK(tree("a: b#c\nd: 1 # c\ne: x:y\nf: a [b] {c}, d\ng: 1\t# tab before\n") ==
        "{a: b#c, d: 1, e: x:y, f: a [b] {c}, d, g: 1}");
  CHECK(tree("url: http://example.org/a?b=1\nneg: -3\nnull_word: null\ntilde: ~\n") ==
        "{url: http://example.org/a?b=1, neg: -3, null_word: null, tilde: ~}");
  CHECK(parsed("tilde: ~\n").find("tilde")->isScalar());
}

TEST_CASE("empty values are null", "[scenario]") {
  CHECK(tree("a:\nb:   # nothing\nc: 1\nd:\n", true) == "{a: ~@1:3, b: ~@2:3, c: 1@3:4, d: ~@4:3}@1:1");
  CHECK(tree("- \n-\n- 1\n") == "[~, ~, 1]");
  const YamlNode empty = parsed("");
  CHECK(empty.isNull());
  CHECK(empty.line == 0);
  CHECK(parsed("# only a comment\n\n   \n").isNull());
  CHECK(parsed("---\n...\n").isNull());
  CHECK(tree("a: {k: }\n") == "{a: {k: ~}}");
  CHECK(tree("outer:\n  inner:\nnext: 1\n") == "{outer: {inner: ~}, next: 1}");
}

TEST_CASE("document markers directives comments and CRLF are accepted", "[scenario]") {
  const std::string lf = "%YAML 1.2\n---\n# c\na: 1   \nb:\n  - [1, 2]\n...\n# after the end\n";
  CHECK(tree(lf) == "{a: 1, b: [[1, 2]]}");
  CHECK(tree("%YAML:1.0\n---\nk: v\n") == "{k: v}");
  CHECK(tree("--- # start\nk: v\n") == "{k: v}");
  std::string crlf;
  for (char c : lf) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  CHECK(tree(crlf, true) == tree(lf, true));
  CHECK(parsed("a: \"x\"\r\nb: 'y'\r\n").find("b")->text == "y");
  CHECK(tree("\xEF\xBB\xBFk: v\n") == "{k: v}");
  CHECK(tree("a: 1") == "{a: 1}");
}

TEST_CASE("the root may be a sequence a scalar or an indented mapping", "[scenario]") {
  CHECK(tree("- 1\n- 2\n") == "[1, 2]");
  CHECK(tree("hello world\n", true) == "hello world@1:1");
  CHECK(tree("\"quoted\"\n") == "'quoted'");
  CHECK(tree("[a, {b: c}]\n") == "[a, {b: c}]");
  CHECK(tree("  a: 1\n  b: 2\n", true) == "{a: 1@1:6, b: 2@2:6}@1:3");
  CHECK(std::string(yamlKindName(YamlNode::Kind::kMapping)) == "mapping");
  CHECK(std::string(yamlKindName(YamlNode::Kind::kNull)) == "null");
}

namespace {

struct Refusal {
  const char* what;
  std::string text;
  int line;
  int column;
  const char* says;  // a piece of the message
};

std::vector<Refusal> refusals() {
  std::string too_deep;
  for (int i = 0; i <= kYamlMaxDepth; ++i) too_deep += "[";
  std::string block_deep;
  for (int i = 0; i <= kYamlMaxDepth; ++i) block_deep += std::string(2 * i, ' ') + "k:\n";
  block_deep += std::string(2 * (kYamlMaxDepth + 1), ' ') + "k: 1\n";
  return {
      {"tab in indentation", "a:\n\tb: 1\n", 2, 1, "tab in indentation"},
      {"tab after spaces", "a:\n  \tb: 1\n", 2, 3, "tab in indentation"},
      {"tab after a dash", "-\tx\n", 1, 2, "tab after '-'"},
      {"duplicate key", "x: 1\ny: 2\nx: 3\n", 3, 1, "duplicate key 'x' (first on line 1)"},
      {"duplicate quoted key", "a:\n  \"k\": 1\n  k: 2\n", 3, 3, "duplicate key 'k' (first on line 2)"},
      {"duplicate flow key", "m: {a: 1,\n  a: 2}\n", 2, 3, "duplicate key 'a' (first on line 1)"},
      {"anchor", "a: &x 1\n", 1, 4, "anchors ('&')"},
      {"alias", "a: 1\nb: *x\n", 2, 4, "aliases ('*')"},
      {"tag", "m: !!opencv-matrix\n", 1, 4, "tags ('!')"},
      {"tag in flow", "m: [1, !x 2]\n", 1, 8, "tags ('!')"},
      {"literal block scalar", "a: |\n  text\n", 1, 4, "block scalars"},
      {"folded block scalar", "a: >-\n  text\n", 1, 4, "block scalars"},
      {"complex key", "? a\n: b\n", 1, 1, "complex keys ('?')"},
      {"unterminated double quote", "a: 1\nb: \"abc\n", 2, 4, "unterminated string"},
      {"unterminated single quote", "- 'it''s\n", 1, 3, "unterminated string"},
      {"quote continued on the next line", "a: \"ab\n  cd\"\n", 1, 4, "unterminated string"},
      {"unterminated bracket", "a: [1, 2,\n  3\n", 1, 4, "'[' is not closed (end of input)"},
      {"unclosed bracket before a key", "a: [1, 2,\n  3\nb: 4\n", 3, 1,
       "the '[' at line 1, column 4 is still open"},
      {"unterminated brace", "a:\n  - {x: 1\n", 2, 5, "'{' is not closed"},
      {"bracket before a document marker", "a: [1,\n---\n", 1, 4, "before the document marker on line 2"},
      {"bad escape", "a: \"\\x41\"\n", 1, 5, "unsupported escape '\\x'"},
      {"short unicode escape", "a: \"\\u12\"\n", 1, 5, "4 hexadecimal digits"},
      {"surrogate escape", "a: \"\\ud800\"\n", 1, 5, "surrogate"},
      {"bad indentation", "a:\n    b: 1\n  c: 2\n", 3, 3, "matches no enclosing block"},
      {"deeper line after a value", "a: 1\n  b: 2\n", 2, 3, "deeper indentation after the value of key 'a'"},
      {"key without value then deeper unrelated indentation", "a:\nb: 1\n    c: 2\n", 3, 5,
       "deeper indentation after the value of key 'b'"},
      {"plain scalar on two lines", "a:\n  two\n  lines\n", 3, 3, "does not continue"},
      {"sequence entry misaligned", "s:\n  - 1\n   - 2\n", 3, 4,
       "deeper indentation after the sequence entry"},
      {"key among sequence entries", "- 1\nk: 2\n", 2, 1, "expected a sequence entry '- '"},
      {"key after an indented sequence", "a:\n  - 1\n  k: 2\n", 3, 3, "expected a sequence entry '- '"},
      {"sequence entry among keys", "a: 1\n- 2\n", 2, 1, "a sequence entry '- ' where a key"},
      {"sequence on the key's line", "a: - 1\n", 1, 4, "may not start on the line of its key"},
      {"second document", "a: 1\n---\nb: 2\n", 2, 1, "a second document"},
      {"second document after the end", "a: 1\n...\n---\n", 3, 1, "a second document"},
      {"content after the end", "a: 1\n...\nb: 2\n", 3, 1, "after the document end marker"},
      {"content on the start line", "--- a: 1\n", 1, 5, "nothing may follow '---'"},
      {"directive without start", "%YAML 1.2\na: 1\n", 1, 1, "must be followed by '---'"},
      {"unknown directive", "%TAG ! x\n---\n", 1, 1, "directive '%TAG' is not supported"},
      {"newer version", "%YAML 2.0\n---\n", 1, 7, "unsupported YAML version"},
      {"control character", "a: 1\nb: x\x01y\n", 2, 5, "control character 0x01"},
      {"lone carriage return", "a: 1\rb: 2\n", 1, 5, "control character 0x0d"},
      {"delete character", "a: \x7f\n", 1, 4, "control character 0x7f"},
      {"flow depth cap", too_deep, 1, kYamlMaxDepth + 1, "nesting deeper than 32 levels"},
      {"block depth cap", block_deep, kYamlMaxDepth + 1, 2 * kYamlMaxDepth + 1, "nesting deeper"},
      {"key value inside brackets", "a: [x: 1]\n", 1, 6, "'key: value' inside '[...]'"},
      {"quoted key value inside brackets", "a: [\"x\": 1]\n", 1, 8, "'key: value' inside '[...]'"},
      {"empty flow item", "a: [1, , 2]\n", 1, 8, "empty item before ','"},
      {"mismatched bracket", "a: [1, 2}\n", 1, 9, "expected ',' or ']' after the item, found '}'"},
      {"flow key without colon", "a: {b}\n", 1, 6, "expected ':' after key 'b'"},
      {"flow key colon without space", "a: {b:1}\n", 1, 7, "must be followed by a space"},
      {"block key colon without space", "a: 1\nb:2\n", 2, 3, "must be followed by a space"},
      {"two values on a key line", "a: b: c\n", 1, 5, "may not hold ': '"},
      {"text after a quoted value", "a: \"x\" y\n", 1, 8, "unexpected text after the value: 'y'"},
      {"text after a flow value", "a: [1] 2\n", 1, 8, "unexpected text after the value: '2'"},
      {"space in a plain key", "my key: 1\n", 1, 7, "'my key' is not a key"},
      {"flow collection as a key", "a: 1\n[b]: 2\n", 2, 1, "flow collections as keys"},
      {"percent starting a value", "a: %x\n", 1, 4, "'%' may not start a plain value"},
      {"hash without a space in flow", "a: [1,#c\n]\n", 1, 7, "'#' starts a comment only after a space"},
      {"question mark starting a value", "a: [1, ?x]\n", 1, 8, "'?' may not start a plain value"},
      {"colon starting a flow value", "a: [1, :2]\n", 1, 8, "may not start with ':'"},
      {"dash inside flow", "a: [- 1]\n", 1, 5, "block sequence entries"},
      {"closing bracket in block", "a: ]\n", 1, 4, "unexpected ']'"},
      {"root scalar continued", "hello\nworld\n", 2, 1, "more content after the document's single value"},
      {"line left of an indented root", "  a: 1\nb: 2\n", 2, 1,
       "less than that of the document's first line"},
  };
}

}  // namespace

TEST_CASE("refusals name line column and reason", "[scenario]") {
  for (const Refusal& r : refusals()) {
    SECTION(r.what) {
      YamlNode root;
      const YamlError error = parseYaml(r.text, &root);
      INFO(r.text);
      INFO(error.toString());
      REQUIRE_FALSE(error.ok());
      CHECK(error.line == r.line);
      CHECK(error.column == r.column);
      CHECK(error.message.find(r.says) != std::string::npos);
      CHECK(error.toString().rfind("line " + std::to_string(r.line) + ", column ", 0) == 0);
    }
  }
}

TEST_CASE("the root is untouched on failure", "[scenario]") {
  YamlNode root;
  REQUIRE(parseYaml("keep: [1, 2]\n", &root).ok());
  const std::string before = dump(root, true);
  for (const Refusal& r : refusals()) {
    INFO(r.what);
    CHECK_FALSE(parseYaml(r.text, &root).ok());
    CHECK(dump(root, true) == before);
  }
  CHECK(parseYaml("a: 1\n", nullptr).ok());
}

TEST_CASE("inputs over the size cap are refused as a whole", "[scenario]") {
  std::string big(kYamlMaxInputBytes + 1, ' ');
  big[0] = 'a';
  YamlNode root;
  const YamlError error = parseYaml(big, &root);
  REQUIRE_FALSE(error.ok());
  CHECK(error.line == 0);
  CHECK(error.message.find("larger than the limit") != std::string::npos);
  CHECK(error.toString() == error.message);
  CHECK(YamlError().toString() == "ok");
}

namespace {

YamlNode scalar(const std::string& text, bool quoted = false) {
  YamlNode node;
  node.kind = YamlNode::Kind::kScalar;
  node.text = text;
  node.quoted = quoted;
  return node;
}

}  // namespace

TEST_CASE("scalars convert to double when they are finite decimal numbers", "[scenario]") {
  const std::vector<std::pair<std::string, double>> good = {
      {"1e-3", 1e-3},    {"-2", -2.0},
      {"0.5", 0.5},      {"+4", 4.0},
      {".5", 0.5},       {"1.", 1.0},
      {"0", 0.0},        {"-0.0", 0.0},
      {"2.5E+2", 250.0}, {"1.7976931348623157e308", 1.7976931348623157e308}};
  for (const auto& [text, expected] : good) {
    INFO(text);
    double v = -99.0;
    REQUIRE(scalarToDouble(scalar(text), &v));
    CHECK(v == expected);
  }
  for (const char* text :
       {"nan", ".nan", "NaN", "inf", ".inf", "-.inf", "1.2.3", "0x10",  "1e",  "1e+", "e3",
        ".",   "-",    "",    "1 ",  " 1",   "007",   "1_000", "1e400", "--1", "1,5", "true"}) {
    INFO(text);
    double v = -99.0;
    CHECK_FALSE(scalarToDouble(scalar(text), &v));
    CHECK(v == -99.0);
  }
  double v = -99.0;
  CHECK_FALSE(scalarToDouble(scalar("1.5", true), &v));
  CHECK_FALSE(scalarToDouble(YamlNode(), &v));
  CHECK(v == -99.0);
}

TEST_CASE("scalars convert to int64 when they are decimal integers in range", "[scenario]") {
  const std::vector<std::pair<std::string, std::int64_t>> good = {
      {"-2", -2},
      {"0", 0},
      {"+17", 17},
      {"9223372036854775807", std::numeric_limits<std::int64_t>::max()},
      {"-9223372036854775808", std::numeric_limits<std::int64_t>::min()}};
  for (const auto& [text, expected] : good) {
    INFO(text);
    std::int64_t v = -99;
    REQUIRE(scalarToInt(scalar(text), &v));
    CHECK(v == expected);
  }
  for (const char* text : {"9223372036854775808", "-9223372036854775809", "1.0", "1e3", "0x10", "010", "-",
                           "", "12a", "nan", " 3"}) {
    INFO(text);
    std::int64_t v = -99;
    CHECK_FALSE(scalarToInt(scalar(text), &v));
    CHECK(v == -99);
  }
  std::int64_t v = -99;
  CHECK_FALSE(scalarToInt(scalar("3", true), &v));
  CHECK(v == -99);
}

TEST_CASE("scalars convert to bool only from true and false", "[scenario]") {
  bool v = false;
  REQUIRE(scalarToBool(scalar("true"), &v));
  CHECK(v);
  REQUIRE(scalarToBool(scalar("false"), &v));
  CHECK_FALSE(v);
  v = true;
  for (const char* text : {"True", "yes", "on", "1", "", "false "}) {
    INFO(text);
    CHECK_FALSE(scalarToBool(scalar(text), &v));
  }
  CHECK_FALSE(scalarToBool(scalar("true", true), &v));
  CHECK(v);
  const YamlNode root = parsed("flag: true\nlist: [false]\n");
  REQUIRE(scalarToBool(*root.find("flag"), &v));
  CHECK(v);
  CHECK_FALSE(scalarToBool(*root.find("list"), &v));
}

TEST_CASE("random mutations of a valid document never crash", "[scenario]") {
  const std::string base =
      "%YAML 1.2\n"
      "---\n"
      "camera: {model: pinhole, size: [640, 480], k: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]}\n"
      "targets:\n"
      "  - name: \"plate \\u00e9\"  # comment\n"
      "    markers:\n"
      "    - {id: 1, side: 0.05, t: [0, 0, 0]}\n"
      "    - id: 2\n"
      "      side: 'two''s'\n"
      "  - name: box\n"
      "    box: {size: [0.1, 0.2,\n"
      "      0.3], faces: 6, }\n"
      "trajectory:\n"
      "- [0, 0, 1, 0, 0, 0]\n"
      "-\n"
      "  - 1\n"
      "empty:\n"
      "...\n";
  REQUIRE(parseYaml(base, nullptr).ok());
  const std::string alphabet = " \t\n\r:-#[]{},\"'\\&*!|>?%.0aZ_";
  std::mt19937 rng(20240611u);
  int accepted = 0;
  int refused = 0;
  int bad_reports = 0;
  YamlNode keep = parsed("keep: 1\n");
  const std::string keep_dump = dump(keep, true);
  for (int trial = 0; trial < 4000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = rng() % text.size();
      const char c = rng() % 8 == 0 ? static_cast<char>(rng() % 256) : alphabet[rng() % alphabet.size()];
      switch (rng() % 4) {
        case 0: text[at] = c; break;
        case 1: text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c); break;
        case 2: text.erase(at, 1 + rng() % 3); break;
        default: text.resize(at); break;
      }
    }
    YamlNode root = keep;
    const YamlError error = parseYaml(text, &root);
    const int lines = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    if (error.ok()) {
      ++accepted;
    } else {
      ++refused;
      if (error.message.empty() || error.line < 1 || error.line > lines || error.column < 1 ||
          dump(root, true) != keep_dump) {
        ++bad_reports;
        UNSCOPED_INFO("trial " << trial << ": " << error.toString());
      }
    }
  }
  CHECK(bad_reports == 0);
  CHECK(accepted > 0);
  CHECK(refused > 0);
}

}  // namespace fidpose::scenario
