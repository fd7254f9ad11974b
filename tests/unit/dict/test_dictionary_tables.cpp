// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "dict/dictionary.hpp"
#include "dict/predefined_codes.hpp"
#include "unit/dict/dict_test_util.hpp"

namespace fidpose {
namespace {

struct Expected {
  const char* name;
  int marker_size;
  int marker_count;
  int max_correction_bits;
};

// OpenCV's enum order, names, sizes and 5.1.0 correction capacities (opencv_predefined.txt headers).
constexpr std::array<Expected, kDictionaryCount> kExpected = {{
    {"DICT_4X4_50", 4, 50, 1},           {"DICT_4X4_100", 4, 100, 1},
    {"DICT_4X4_250", 4, 250, 1},         {"DICT_4X4_1000", 4, 1000, 0},
    {"DICT_5X5_50", 5, 50, 3},           {"DICT_5X5_100", 5, 100, 3},
    {"DICT_5X5_250", 5, 250, 2},         {"DICT_5X5_1000", 5, 1000, 2},
    {"DICT_6X6_50", 6, 50, 6},           {"DICT_6X6_100", 6, 100, 5},
    {"DICT_6X6_250", 6, 250, 5},         {"DICT_6X6_1000", 6, 1000, 4},
    {"DICT_7X7_50", 7, 50, 9},           {"DICT_7X7_100", 7, 100, 8},
    {"DICT_7X7_250", 7, 250, 8},         {"DICT_7X7_1000", 7, 1000, 6},
    {"DICT_ARUCO_ORIGINAL", 5, 1024, 1}, {"DICT_APRILTAG_16h5", 4, 30, 2},
    {"DICT_APRILTAG_25h9", 5, 35, 4},    {"DICT_APRILTAG_36h10", 6, 2320, 4},
    {"DICT_APRILTAG_36h11", 6, 587, 5},  {"DICT_ARUCO_MIP_36h12", 6, 250, 5},
}};

const Dictionary& dictAt(int i) { return dictionary(static_cast<DictionaryId>(i)); }

}  // namespace

TEST_CASE("all 22 OpenCV dictionaries are present with OpenCV's enum values, names and sizes", "[dict]") {
  SECTION("enum values") {
    CHECK(static_cast<int>(DictionaryId::DICT_4X4_50) == 0);
    CHECK(static_cast<int>(DictionaryId::DICT_7X7_1000) == 15);
    CHECK(static_cast<int>(DictionaryId::DICT_ARUCO_ORIGINAL) == 16);
    CHECK(static_cast<int>(DictionaryId::DICT_APRILTAG_36h11) == 20);
    CHECK(static_cast<int>(DictionaryId::DICT_ARUCO_MIP_36h12) == 21);
    CHECK(kDictionaryCount == 22);
  }
  SECTION("each entry") {
    for (int i = 0; i < kDictionaryCount; ++i) {
      const Dictionary& d = dictAt(i);
      INFO(kExpected[i].name);
      CHECK(static_cast<int>(d.id) == i);
      CHECK(std::string(d.name) == kExpected[i].name);
      CHECK(d.marker_size == kExpected[i].marker_size);
      CHECK(d.marker_count == kExpected[i].marker_count);
      CHECK(d.max_correction_bits == kExpected[i].max_correction_bits);
      REQUIRE(d.codes != nullptr);
      const int bits = d.marker_size * d.marker_size;
      for (int id = 0; id < d.marker_count; ++id) CHECK((d.codes[id] >> bits) == 0);
    }
  }
  SECTION("findDictionary by OpenCV name") {
    for (int i = 0; i < kDictionaryCount; ++i) CHECK(findDictionary(kExpected[i].name) == &dictAt(i));
    CHECK(findDictionary("DICT_6X6_251") == nullptr);
    CHECK(findDictionary("dict_6x6_250") == nullptr);
    CHECK(findDictionary("") == nullptr);
  }
  SECTION("spot codes from the dump") {
    CHECK(dictionary(DictionaryId::DICT_4X4_50).codes[0] == 0xb532);
    CHECK(dictionary(DictionaryId::DICT_4X4_50).codes[49] == 0x5013);
  }
}

TEST_CASE("the _50/_100/_250 dictionaries are prefixes sharing the _1000 storage", "[dict]") {
  for (int family = 0; family < 4; ++family) {
    const Dictionary& big = dictAt(4 * family + 3);
    for (int j = 0; j < 3; ++j) {
      const Dictionary& small = dictAt(4 * family + j);
      INFO(small.name);
      CHECK(small.codes == big.codes);
      CHECK(small.marker_count < big.marker_count);
    }
  }
}

TEST_CASE("minimum Hamming distances over all ids and rotations match the published values", "[dict]") {
  // d_min = min |rot90(code(i), k) xor code(j)| over (j, k) != (i, 0): a code against every rotation of
  // every other code and against its own three non-identity rotations.
  SECTION("values listed in testdata/README.md") {
    const std::vector<std::pair<DictionaryId, int>> published = {
        {DictionaryId::DICT_4X4_50, 4},           {DictionaryId::DICT_4X4_1000, 2},
        {DictionaryId::DICT_5X5_50, 8},           {DictionaryId::DICT_6X6_250, 11},
        {DictionaryId::DICT_7X7_50, 19},          {DictionaryId::DICT_APRILTAG_36h11, 11},
        {DictionaryId::DICT_ARUCO_MIP_36h12, 12}, {DictionaryId::DICT_ARUCO_ORIGINAL, 0},
    };
    for (const auto& [id, value] : published) {
      INFO(dictionary(id).name);
      CHECK(minimumHammingDistance(dictionary(id)) == value);
    }
  }
  SECTION("the generator's cached values equal the computed ones, and OpenCV's capacity is the safe one") {
    for (int i = 0; i < kDictionaryCount; ++i) {
      const Dictionary& d = dictAt(i);
      INFO(d.name);
      const int dmin = minimumHammingDistance(d);
      CHECK(detail::kPredefinedMinimumDistance[i] == dmin);
      // Every dictionary but ARUCO_ORIGINAL corrects exactly floor((d_min - 1) / 2) by default.
      if (d.id != DictionaryId::DICT_ARUCO_ORIGINAL) CHECK(d.max_correction_bits == (dmin - 1) / 2);
    }
  }
  SECTION("ARUCO_ORIGINAL's zero comes from rotation-symmetric codes") {
    const Dictionary& d = dictionary(DictionaryId::DICT_ARUCO_ORIGINAL);
    int symmetric = 0;
    for (int id = 0; id < d.marker_count; ++id) {
      const auto rot = test::rotations(d.codes[id], d.marker_size);
      if (rot[0] == rot[1] || rot[0] == rot[2]) ++symmetric;
    }
    CHECK(symmetric > 0);
  }
}

TEST_CASE("rotateCode90 turns the grid counter-clockwise like numpy rot90", "[dict]") {
  SECTION("a single cell moves from the top-right to the top-left corner") {
    // 3x3 grid, cell (0, 2) is bit 8-2 = 6; rot90 moves the top-right cell to the top-left, (0, 0) = bit 8.
    CHECK(rotateCode90(std::uint64_t{1} << 6, 3) == std::uint64_t{1} << 8);
    // and the top-left cell to the bottom-left, (2, 0) = bit 8-6 = 2.
    CHECK(rotateCode90(std::uint64_t{1} << 8, 3) == std::uint64_t{1} << 2);
  }
  SECTION("each single cell of a 4x4 grid lands where numpy's rot90 puts it") {
    // numpy: rot90([[1, 2], [3, 4]]) == [[2, 4], [1, 3]].
    const int n = 4;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const std::uint64_t in = std::uint64_t{1} << (15 - (r * n + c));
        // numpy: out[r'][c'] = in[c'][n-1-r'], so input cell (r, c) lands at (n-1-c, r).
        const std::uint64_t want = std::uint64_t{1} << (15 - ((n - 1 - c) * n + r));
        CHECK(rotateCode90(in, n) == want);
      }
    }
  }
  SECTION("four turns are the identity, for every code of every dictionary") {
    for (int i = 0; i < kDictionaryCount; ++i) {
      const Dictionary& d = dictAt(i);
      for (int id = 0; id < d.marker_count; ++id) {
        std::uint64_t c = d.codes[id];
        for (int k = 0; k < 4; ++k) c = rotateCode90(c, d.marker_size);
        REQUIRE(c == d.codes[id]);
        REQUIRE(std::popcount(rotateCode90(d.codes[id], d.marker_size)) == std::popcount(d.codes[id]));
      }
    }
  }
}

TEST_CASE("markerCells draws the black border and the code, first cell = MSB, 1 = white", "[dict]") {
  const Dictionary& d = dictionary(DictionaryId::DICT_4X4_50);
  std::array<std::uint8_t, 36> cells{};
  markerCells(d, 0, cells.data());  // 0xb532 = 1011 0101 0011 0010
  const std::array<std::uint8_t, 36> expected = {
      0, 0, 0, 0, 0, 0,  //
      0, 1, 0, 1, 1, 0,  //
      0, 0, 1, 0, 1, 0,  //
      0, 0, 0, 1, 1, 0,  //
      0, 0, 0, 1, 0, 0,  //
      0, 0, 0, 0, 0, 0,  //
  };
  CHECK(cells == expected);
  SECTION("codeFromCells reads it back, for every code of every dictionary") {
    for (int i = 0; i < kDictionaryCount; ++i) {
      const Dictionary& di = dictAt(i);
      std::vector<std::uint8_t> grid(static_cast<std::size_t>((di.marker_size + 2) * (di.marker_size + 2)));
      for (int id = 0; id < di.marker_count; ++id) {
        markerCells(di, id, grid.data());
        REQUIRE(codeFromCells(grid.data(), di.marker_size) == di.codes[id]);
      }
    }
  }
  SECTION("an id out of range gives an all-black grid") {
    cells.fill(7);
    markerCells(d, 50, cells.data());
    for (std::uint8_t v : cells) CHECK(v == 0);
    cells.fill(7);
    markerCells(d, -1, cells.data());
    for (std::uint8_t v : cells) CHECK(v == 0);
  }
}

}  // namespace fidpose
