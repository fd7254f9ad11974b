// SPDX-License-Identifier: Apache-2.0
// Every schema and syntax error of the marker map format names its line and key path.

#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <vector>

#include "map/grid_board.hpp"
#include "map/map_yaml.hpp"

namespace fidpose {
namespace {

// Lines 1-4; marker entries start on line 5.
const std::string kHeader = "fidpose_map: 1\nname: board\nversion: 1\nmarkers:\n";
const std::string kGood =
    "  - {id: 7, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}\n";

std::string marker(const std::string& fields) { return "  - {" + fields + "}\n"; }
std::string coded(const std::string& extra, const std::string& side = "0.05") {
  return marker("id: 8, dictionary: DICT_6X6_250, side_m: " + side +
                ", t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]" + extra);
}

struct ErrorCase {
  const char* what;
  std::string text;
  int line;          // expected line (0: not tied to a line)
  const char* path;  // expected key path ("markers[2].side_m"; "" for none)
  const char* says;  // a piece of the message
};

std::vector<ErrorCase> errorCases() {
  const std::string h = kHeader;
  return {
      {"empty text", "", 0, "", "empty"},
      {"only comments", "# nothing\n\n", 0, "", "empty"},
      {"not a marker map", "camera_matrix: 1\n", 1, "camera_matrix", "first key must be 'fidpose_map"},
      {"a newer format", "fidpose_map: 2\nname: b\nversion: 1\nmarkers: []\n", 1, "fidpose_map",
       "unsupported format version 2"},
      {"format not an integer", "fidpose_map: one\n", 1, "fidpose_map", "must be an integer, not 'one'"},
      {"unknown top-level key", "fidpose_map: 1\nowner: me\n", 2, "owner",
       "unknown key (known here: fidpose_map, name"},
      {"top-level key twice", "fidpose_map: 1\nname: a\nname: b\n", 3, "name", "duplicate key 'name'"},
      {"name missing", "fidpose_map: 1\nversion: 1\nmarkers: []\n", 0, "name", "missing required"},
      {"version missing", "fidpose_map: 1\nname: a\nmarkers: []\n", 0, "version", "missing required"},
      {"markers missing", "fidpose_map: 1\nname: a\nversion: 1\n", 0, "markers", "missing required"},
      {"negative version", "fidpose_map: 1\nname: a\nversion: -3\n", 3, "version", "non-negative"},
      {"fractional version", "fidpose_map: 1\nname: a\nversion: 1.5\n", 3, "version",
       "must be a non-negative integer, not '1.5'"},
      {"name too long", "fidpose_map: 1\nname: " + std::string(64, 'n') + "\n", 2, "name", "longer than 63"},
      {"name empty", "fidpose_map: 1\nname:\n", 2, "name", "missing value"},
      {"unterminated string", "fidpose_map: 1\nname: \"abc\n", 3, "",
       "while scanning a quoted scalar that starts at line 2"},
      {"bad escape", "fidpose_map: 1\nname: \"a\\nb\"\n", 2, "name", "control characters"},
      {"text after a value", "fidpose_map: 1\nname: \"a\" b\n", 2, "", "did not find expected key"},
      {"unquoted colon", "fidpose_map: 1\nname: a: b\n", 2, "", "mapping values are not allowed"},
      {"no space after colon", "fidpose_map: 1\nname:x\n", 3, "", "could not find expected ':'"},
      {"indented top-level key", "fidpose_map: 1\n  name: a\n", 2, "", "mapping values are not allowed"},
      {"tab indentation", h + "\t- {id: 1}\n", 5, "", "cannot start any token"},
      {"markers without entries", "fidpose_map: 1\nname: a\nversion: 1\nmarkers:\n", 4, "markers",
       "expected marker entries"},
      {"markers as a non-empty flow list", "fidpose_map: 1\nname: a\nversion: 1\nmarkers: [1]\n", 4,
       "markers[0]", "must be a mapping of keys, not '1'"},
      {"misaligned entry", h + kGood + "   - {dots: 1}\n", 6, "", "did not find expected '-' indicator"},
      {"unknown field", h + coded(", colour: red"), 5, "markers[0].colour",
       "unknown key (known here: id, dictionary"},
      {"field twice", h + coded(", id: 9"), 5, "markers[0].id", "duplicate key 'id'"},
      {"dictionary missing", h + marker("id: 1, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].dictionary", "missing required field"},
      {"id missing",
       h + marker("dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].id", "missing required field"},
      {"side missing", h + marker("dots: 2, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5, "markers[0].side_m",
       "missing required field"},
      {"position missing", h + marker("dots: 2, side_m: 0.1, q_wxyz: [1, 0, 0, 0]"), 5, "markers[0].t_m",
       "missing required field"},
      {"rotation missing", h + marker("dots: 2, side_m: 0.1, t_m: [0, 0, 0]"), 5, "markers[0].q_wxyz",
       "missing required field"},
      {"two rotations", h + coded(", rpy_deg: [0, 0, 0]"), 5, "markers[0].rpy_deg", "not both"},
      {"negative side", h + kGood + coded("", "-0.05"), 6, "markers[1].side_m", "positive"},
      {"zero side", h + coded("", "0"), 5, "markers[0].side_m", "positive"},
      {"nan side", h + coded("", "nan"), 5, "markers[0].side_m", "must be a finite number, not 'nan'"},
      {"YAML infinity", h + coded("", ".inf"), 5, "markers[0].side_m", "must be a finite number, not '.inf'"},
      {"quoted number", h + coded("", "\"0.05\""), 5, "markers[0].side_m", "not a quoted string"},
      {"side not a number", h + coded("", "5cm"), 5, "markers[0].side_m",
       "must be a finite number, not '5cm'"},
      {"huge side", h + coded("", "1e999"), 5, "markers[0].side_m", "must be a finite number, not '1e999'"},
      {"short position", h + marker("dots: 1, side_m: 0.1, t_m: [0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].t_m", "3 numbers"},
      {"position not a list", h + marker("dots: 1, side_m: 0.1, t_m: 0, q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].t_m", "must be a sequence of 3 numbers, not '0'"},
      {"non-finite position", h + marker("dots: 1, side_m: 0.1, t_m: [0, inf, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].t_m[1]", "must be a finite number, not 'inf'"},
      {"missing list value", h + marker("dots: 1, side_m: 0.1, t_m: [0, , 0], q_wxyz: [1, 0, 0, 0]"), 5, "",
       "did not find expected node content"},
      {"not a unit quaternion", h + marker("dots: 1, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0.01]"),
       5, "markers[0].q_wxyz", "unit quaternion"},
      {"short quaternion", h + marker("dots: 1, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0]"), 5,
       "markers[0].q_wxyz", "4 numbers"},
      {"unknown dictionary",
       h + marker("id: 1, dictionary: DICT_9X9_1, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].dictionary", "unknown dictionary 'DICT_9X9_1'"},
      {"id beyond the dictionary",
       h + marker("id: 250, dictionary: DICT_6X6_250, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].id", "250 is outside DICT_6X6_250's ids 0..249"},
      {"negative id",
       h + marker("id: -1, dictionary: DICT_4X4_50, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].id", "-1 is outside"},
      {"fractional id",
       h + marker("id: 7.5, dictionary: DICT_4X4_50, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].id", "must be an integer, not '7.5'"},
      {"duplicate id",
       h + kGood + "\n" +
           marker("id: 7, dictionary: DICT_6X6_250, side_m: 0.1, t_m: [1, 0, 0], q_wxyz: [1, 0, 0, 0]"),
       7, "markers[1].id", "duplicate: DICT_6X6_250 id 7 is already markers[0]"},
      {"too many dots", h + marker("dots: 10, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].dots", "from 1 to 9"},
      {"no dots", h + marker("dots: 0, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].dots", "from 1 to 9"},
      {"duplicate dots",
       h + marker("dots: 4, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]") +
           marker("dots: 4, side_m: 0.2, t_m: [1, 0, 0], q_wxyz: [1, 0, 0, 0]"),
       6, "markers[1].dots", "already markers[0]"},
      {"dots with an id", h + marker("dots: 4, id: 4, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].id", "not allowed for a dot marker"},
      {"dots with a dictionary",
       h + marker("dots: 4, dictionary: DICT_4X4_50, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]"), 5,
       "markers[0].dictionary", "not allowed for a dot marker"},
      {"short covariance", h + coded(", cov: [1, 2, 3]"), 5, "markers[0].cov", "36 numbers"},
      {"ragged covariance rows",
       h + coded(", cov: [[1, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0], "
                 "[0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 1]]"),
       5, "markers[0].cov", "6 rows of 6"},
      {"asymmetric covariance",
       h + coded(", cov: [1, 0.5, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, "
                 "0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1]"),
       5, "markers[0].cov", "symmetric"},
      {"negative variance",
       h + coded(", cov: [1, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, "
                 "0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1]"),
       5, "markers[0].cov", "non-negative diagonal"},
      {"deeply nested list", h + coded(", cov: [[[1]]]"), 5, "markers[0].cov", "6 rows of 6"},
      {"unterminated list", h + "  - {dots: 1, side_m: 0.1, t_m: [0, 0, 0,\n", 6, "",
       "did not find expected node content"},
      {"unterminated mapping", h + "  - {dots: 1, side_m: 0.1\n", 6, "", "did not find expected ',' or '}'"},
      {"mapping separator missing", h + "  - {dots: 1 side_m: 0.1}\n", 5, "",
       "did not find expected ',' or '}'"},
      {"text after an entry", h + "  - {dots: 1, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]} x\n", 5,
       "", "did not find expected '-' indicator"},
      {"an entry below its dash, incomplete", h + "  -\n    dots: 1\n", 6, "markers[0].side_m",
       "missing required field"},
      {"block entry misaligned key",
       h + "  - dots: 1\n    side_m: 0.1\n     t_m: [0, 0, 0]\n    q_wxyz: [1, 0, 0, 0]\n", 7, "",
       "mapping values are not allowed"},
      {"block entry unknown key", h + "  - dots: 1\n    side: 0.1\n", 6, "markers[0].side", "unknown key"},
      {"block entry missing field", h + "  - dots: 1\n    side_m: 0.1\n    t_m: [0, 0, 0]\n", 5,
       "markers[0].q_wxyz", "missing required field"},
      {"entry outside markers", "fidpose_map: 1\n- {dots: 1}\n", 2, "", "did not find expected key"},
  };
}

}  // namespace

TEST_CASE("Every schema and syntax error names its line and key path", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  REQUIRE(map.setName("kept").ok());
  for (const ErrorCase& c : errorCases()) {
    const ParseError e = parseMarkerMap(c.text, &map);
    INFO(c.what << "\n--- text:\n" << c.text << "--- message: " << e.message);
    REQUIRE_FALSE(e.ok());
    CHECK(e.code == StatusCode::kParseError);
    CHECK(e.line == c.line);
    CHECK(std::string(e.path) == c.path);
    const std::string message = e.message;
    CHECK(message.find(c.says) != std::string::npos);
    if (c.line > 0) CHECK(message.find("(line " + std::to_string(c.line) + ", column ") != std::string::npos);
    if (c.path[0]) CHECK(message.rfind(std::string(c.path) + ": ", 0) == 0);
    CHECK(map.name() == "kept");
  }
}

TEST_CASE("Valid variations of the syntax are accepted", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  const auto reads = [&](const std::string& text) {
    const ParseError e = parseMarkerMap(text, &map);
    INFO(text << "--- message: " << e.message);
    CHECK(e.ok());
    return e.ok();
  };
  SECTION("same id in two dictionaries, a dot marker with the same number") {
    REQUIRE(
        reads(kHeader + kGood +
              marker("id: 7, dictionary: DICT_4X4_50, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]") +
              marker("dots: 7, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]")));
    CHECK(map.size() == 3);
  }
  SECTION("entries in column 1, keys in any order, a frame and comments") {
    REQUIRE(
        reads("fidpose_map: 1   # format\nversion: 0\nframe: plain words\nmarkers:\n"
              "- {q_wxyz: [1, 0, 0, 0], t_m: [1, 2, 3], side_m: 1, dots: 9}  # last\n"
              "- side_m: 2\n  dots: 8\n  t_m: [0, 0, 0]\n\n  # inside an entry\n  rpy_deg: [10, 20, 30]\n"
              "name: \"after \\\"markers\\\"\"\n"));
    CHECK(map.name() == "after \"markers\"");
    CHECK(map.frame() == "plain words");
    CHECK(map.size() == 2);
    CHECK(map.findDots(8) == 1);
  }
  SECTION("any YAML spelling: single quotes, flow entries, a trailing comma, an entry below its dash") {
    REQUIRE(
        reads("fidpose_map: 1\nname: 'it''s'\nversion: 2\n"
              "markers: [{dots: 1, side_m: 0.1, t_m: [0, 0, 0,], q_wxyz: [1, 0, 0, 0]},\n"
              "          {dots: 2, side_m: 0.1, t_m: [1, 0, 0], q_wxyz: [1, 0, 0, 0]}]\n"));
    CHECK(map.name() == "it's");
    CHECK(map.size() == 2);
    REQUIRE(reads(kHeader + "  -\n    dots: 3\n    side_m: 0.1\n    t_m:\n      - 0\n      - 0\n      - 0\n"
                            "    q_wxyz: [1, 0, 0, 0]\n"));
    CHECK(map.findDots(3) == 0);
  }
  SECTION("a nearly unit quaternion is normalised") {
    REQUIRE(reads(kHeader + marker("dots: 1, side_m: 0.1, t_m: [0, 0, 0], q_wxyz: [1.0000005, 0, 0, 0]")));
    CHECK(map.marker(0).q_T_M.w() == 1.0);
  }
  SECTION("an empty marker list") {
    REQUIRE(reads("fidpose_map: 1\nname: none\nversion: 1\nmarkers: []   # none yet\n"));
    CHECK(map.empty());
  }
}

TEST_CASE("Corrupted and truncated map texts are read or refused, never half-read", "[map]") {
  MarkerMap source;
  REQUIRE(source.init(16).ok());
  REQUIRE(makeGridBoard(2, 2, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, &source).ok());
  MapMarker m = MapMarker::dotted(3, 0.1, source.poseT(0));
  m.has_covariance = true;
  m.cov_T_M.setIdentity();
  REQUIRE(source.add(m).ok());
  const std::string text = formatMarkerMap(source);

  MarkerMap map;
  REQUIRE(map.init(16).ok());
  MarkerMap scratch;
  REQUIRE(scratch.init(16).ok());
  REQUIRE(map.setName("kept").ok());
  std::mt19937_64 rng(7);
  const char alphabet[] = "-:,[]{}#\"\\ \t\n\r0123456789.eE+xnaid_";
  int refused = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string t = text;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < edits; ++k) {
      const std::size_t at = rng() % t.size();
      switch (rng() % 4) {
        case 0: t[at] = alphabet[rng() % (sizeof(alphabet) - 1)]; break;
        case 1: t.erase(at, 1 + rng() % 4); break;
        case 2: t.insert(at, 1, alphabet[rng() % (sizeof(alphabet) - 1)]); break;
        default: t.resize(at); break;
      }
      if (t.empty()) t.push_back('x');
    }
    const ParseError e = parseMarkerMap(t, &map, &scratch);
    if (e.ok()) {
      REQUIRE(map.size() <= 5);  // whatever was read is a consistent map; put the old one back
      REQUIRE(map.setName("kept").ok());
      continue;
    }
    ++refused;
    REQUIRE(e.message[0] != '\0');
    REQUIRE(map.name() == "kept");
  }
  CHECK(refused > 10000);
}

}  // namespace fidpose

namespace fidpose {

TEST_CASE("Map coordinates and sides beyond a target's size are refused at their component", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  REQUIRE(map.setName("kept").ok());
  const auto refusedWith = [&](const std::string& fields) {
    const ParseError e = parseMarkerMap(kHeader + marker(fields), &map);
    INFO(fields << "\n--- message: " << e.message);
    REQUIRE_FALSE(e.ok());
    CHECK(e.code == StatusCode::kParseError);
    CHECK(e.line == 5);
    CHECK(map.name() == "kept");
    return e;
  };
  SECTION("t = 1e308 and -1e5") {
    const ParseError far = refusedWith("dots: 1, side_m: 0.1, t_m: [0, 0, 1e308], q_wxyz: [1, 0, 0, 0]");
    CHECK(std::string(far.path) == "markers[0].t_m[2]");
    CHECK(std::string(far.message) ==
          "markers[0].t_m[2]: must be within +-10000 m, not '1e308' (line 5, column 40)");
    CHECK(std::string(refusedWith("dots: 1, side_m: 0.1, t_m: [-1e5, 0, 0], q_wxyz: [1, 0, 0, 0]").path) ==
          "markers[0].t_m[0]");
  }
  SECTION("a side of 1e300 and of 100.5") {
    const ParseError huge = refusedWith("dots: 1, side_m: 1e300, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]");
    CHECK(std::string(huge.path) == "markers[0].side_m");
    CHECK(std::string(huge.message).find("must be at most 100 m, not '1e300'") != std::string::npos);
    CHECK(std::string(refusedWith("dots: 1, side_m: 100.5, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]").path) ==
          "markers[0].side_m");
  }
  SECTION("the bounds themselves are accepted") {
    const ParseError e = parseMarkerMap(
        kHeader + marker("dots: 1, side_m: 100, t_m: [10000, -10000, 0], q_wxyz: [1, 0, 0, 0]"), &map);
    INFO(e.message);
    REQUIRE(e.ok());
    CHECK(map.marker(0).t_T_M.x() == kMaxMapPositionM);
    CHECK(map.marker(0).side_m == kMaxMapMarkerSideM);
  }
}

TEST_CASE("A map file follows the one byte rule: a leading BOM is read, a NUL refused at its place",
          "[map]") {
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  SECTION("a byte order mark before the first key") {
    const ParseError e = parseMarkerMap("\xEF\xBB\xBF" + kHeader + kGood, &map);
    INFO(e.message);
    REQUIRE(e.ok());
    CHECK(map.name() == "board");
    CHECK(map.size() == 1);
    const ParseError bad = parseMarkerMap(
        "\xEF\xBB\xBF"
        "fidpose_map: x\n",
        &map);
    CHECK(std::string(bad.message) == "fidpose_map: must be an integer, not 'x' (line 1, column 14)");
  }
  SECTION("a NUL byte in a value and in a comment") {
    REQUIRE(map.setName("kept").ok());
    const ParseError value = parseMarkerMap(std::string("fidpose_map: 1\nname: bo\0ard\n", 27), &map);
    CHECK(std::string(value.message) == "a NUL byte (line 2, column 9)");
    const ParseError comment =
        parseMarkerMap(kHeader + std::string("  # \0 the rest\n", 15) + kGood + "  - {junk", &map);
    CHECK(comment.line == 5);
    CHECK(comment.column == 5);
    CHECK(std::string(comment.message).find("a NUL byte") == 0);
    CHECK(map.name() == "kept");
  }
}

}  // namespace fidpose
