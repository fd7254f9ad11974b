// SPDX-License-Identifier: Apache-2.0
#include "text/fields.hpp"

#include <catch2/catch.hpp>

#include <string>

using fidpose::Fields;
using fidpose::ParseError;
using fidpose::StatusCode;
using fidpose::YamlNode;

namespace {

YamlNode tree(const std::string& text) {
  YamlNode root;
  const ParseError e = fidpose::parseYaml(text, &root);
  INFO(e.message);
  REQUIRE(e.ok());
  return root;
}

}  // namespace

TEST_CASE("fields: values in range, defaults kept when absent", "[text][fields]") {
  const YamlNode root = tree(
      "camera:\n  width: 640\n  rate: 29.97\n  on: true\n  name: front\n  mode: fast\n  file: cal.yaml\n"
      "  k: [1, 2.5, -3]\n");
  ParseError error;
  Fields top(&root, "", &error);
  CHECK(top.allowKeys({"camera"}));
  Fields camera = top.section("camera");
  CHECK(camera.present());
  CHECK(camera.path() == "camera");
  int width = 0, height = 480;
  double rate = 0, gain = 2.0;
  bool on = false;
  std::string name, mode, file;
  double k[4] = {};
  int count = 0;
  CHECK(camera.integer("width", 16, 8192, &width));
  CHECK(camera.integer("height", 16, 8192, &height));
  CHECK(camera.number("rate", 0, 1000, &rate, true));
  CHECK(camera.number("gain", 0, 10, &gain));
  CHECK(camera.boolean("on", &on));
  CHECK(camera.text("name", &name, true));
  CHECK(camera.choice("mode", {"fast", "slow"}, &mode));
  CHECK(camera.path("file", "/etc/fidpose", &file));
  CHECK(camera.numbers("k", k, 1, 4, &count));
  REQUIRE(error.ok());
  CHECK(width == 640);
  CHECK(height == 480);
  CHECK(rate == 29.97);
  CHECK(gain == 2.0);
  CHECK(on);
  CHECK(name == "front");
  CHECK(mode == "fast");
  CHECK(file == "/etc/fidpose/cal.yaml");
  CHECK(count == 3);
  CHECK(k[2] == -3.0);
  Fields absent = top.section("lens");
  CHECK_FALSE(absent.present());
  CHECK(absent.integer("n", 0, 1, &width));
  CHECK(width == 640);
}

TEST_CASE("fields: the first error is kept, with the key path and the place", "[text][fields]") {
  const YamlNode root = tree("camera:\n  v4l2:\n    width: 9000\n    widht: 3\nmap: {x: 1}\n");
  SECTION("a value out of range") {
    ParseError error;
    Fields top(&root, "", &error);
    Fields v4l2 = top.section("camera").section("v4l2");
    int width = 640;
    CHECK_FALSE(v4l2.integer("width", 16, 8192, &width));
    CHECK(width == 640);
    CHECK(std::string(error.message) ==
          "camera.v4l2.width: must be an integer in [16, 8192], not '9000' (line 3, "
          "column 12)");
    CHECK(std::string(error.path) == "camera.v4l2.width");
    CHECK(error.line == 3);
    CHECK(error.column == 12);
    // Later reads fail at once and keep the first error.
    CHECK_FALSE(top.section("map").allowKeys({"y"}));
    CHECK(std::string(error.path) == "camera.v4l2.width");
  }
  SECTION("an unknown key") {
    ParseError error;
    Fields v4l2 = Fields(&root, "", &error).section("camera").section("v4l2");
    CHECK_FALSE(v4l2.allowKeys({"width", "height"}));
    CHECK(std::string(error.message) ==
          "camera.v4l2.widht: unknown key (known here: width, height) (line 4, column 5)");
  }
  SECTION("a missing key: at its section, or with no place at the document's root") {
    ParseError error;
    Fields top(&root, "", &error);
    CHECK_FALSE(top.section("camera").require("backend"));
    CHECK(std::string(error.message) == "camera.backend: required key missing (line 1, column 1)");
    CHECK(error.code == StatusCode::kNotFound);
    ParseError error2;
    CHECK_FALSE(Fields(&root, "", &error2).require("tracking"));
    CHECK(std::string(error2.message) == "tracking: required key missing");
  }
  SECTION("a section that is not a mapping, a tag that is not expected") {
    const YamlNode other = tree("camera: [1, 2]\nm: !!opencv-matrix {rows: 1}\n");
    ParseError error;
    Fields top(&other, "", &error);
    Fields camera = top.section("camera");
    CHECK_FALSE(camera.present());
    CHECK(std::string(error.message) ==
          "camera: must be a mapping of keys, not a sequence (line 1, column 9)");
    ParseError error2;
    Fields top2(&other, "", &error2);
    CHECK(top2.section("m", "opencv-matrix").present());
    CHECK(error2.ok());
    top2.section("m");
    CHECK(std::string(error2.message).find("m: unexpected tag '!!opencv-matrix'") == 0);
  }
  SECTION("wrong kinds and values") {
    const YamlNode bad = tree("n: [1]\nb: yes\nc: slow\nt: ''\nk: [1, x]\nq: \"3\"\n");
    auto first = [&](auto read) {
      ParseError error;
      Fields f(&bad, "", &error);
      read(f);
      return std::string(error.message);
    };
    int n = 0;
    bool b = false;
    std::string s;
    double k[2] = {};
    double q = 0;
    CHECK(first([&](Fields& f) { f.integer("n", 0, 9, &n); }) ==
          "n: must be an integer in [0, 9], not a sequence (line 1, column 4)");
    CHECK(first([&](Fields& f) { f.boolean("b", &b); }) ==
          "b: must be true or false, not 'yes' (line 2, column 4)");
    CHECK(first([&](Fields& f) {
            f.choice("c", {"fast", ""}, &s);
          }) == "c: must be one of fast, \"\", not 'slow' (line 3, column 4)");
    CHECK(first([&](Fields& f) { f.text("t", &s, true); }) == "t: must not be empty (line 4, column 4)");
    CHECK(first([&](Fields& f) { f.numbers("k", k, 2, 2); }) ==
          "k[1]: must be a finite number, not 'x' (line 5, column 8)");
    CHECK(first([&](Fields& f) { f.numbers("n", k, 2, 2); }) ==
          "n: must hold 2 numbers, not 1 (line 1, column 4)");
    CHECK(first([&](Fields& f) { f.number("q", 0, 9, &q); }) ==
          "q: must be a number in [0, 9], not '3' (line 6, column 4)");  // quoted: a string
  }
}

TEST_CASE("parse errors are fixed size and cut long texts", "[text][fields]") {
  const std::string long_path(500, 'p');
  const ParseError e =
      ParseError::failure(StatusCode::kParseError, 7, 3, long_path, "%s", std::string(1000, 'x').c_str());
  CHECK(std::string(e.path).size() == ParseError::kPathCapacity - 1);
  CHECK(std::string(e.message).size() == ParseError::kMessageCapacity - 1);
  CHECK(e.line == 7);
  CHECK(ParseError::failure(StatusCode::kNotFound, 0, 5, {}, "gone").toString() == "gone");
  CHECK(ParseError::success().toString() == "ok");
  CHECK(fidpose::resolvePath("/a", "b") == "/a/b");
  CHECK(fidpose::resolvePath("/a/", "b") == "/a/b");
  CHECK(fidpose::resolvePath("/a", "/b") == "/b");
  CHECK(fidpose::resolvePath("", "b") == "b");
  CHECK(fidpose::joinPath("", "a") == "a");
  CHECK(fidpose::indexPath("a.b", 3) == "a.b[3]");
}
