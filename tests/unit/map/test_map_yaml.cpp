// SPDX-License-Identifier: Apache-2.0
#include "map/map_yaml.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "dots/dot_layout.hpp"
#include "map/grid_board.hpp"

namespace fidpose {
namespace {

const char* const kExample = R"(# the bench board, measured 2024-03
fidpose_map: 1
name: bench-board
version: 3
frame: "T: board centre, x right, y up"   # quoted: it holds ': '

markers:
  - {id: 7, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.1, 0.0, 0.0], q_wxyz: [1, 0, 0, 0]}
  - {dots: 3, side_m: 0.08, t_m: [-0.1, +0.2, 1e-3],
     rpy_deg: [0, 0, 90]}
  # a marker from bundle adjustment, with its covariance
  - id: 9
    dictionary: DICT_APRILTAG_36h11
    side_m: 0.1
    t_m: [0, 0.25, 0]
    q_wxyz: [0.7071067811865476, 0.7071067811865476, 0, 0]
    cov: [[1e-8, 0, 0, 0, 0, 0],
          [0, 1e-8, 0, 0, 0, 0],
          [0, 0, 4e-8, 0, 0, 0],   # z is less certain
          [0, 0, 0, 1e-6, 0, 0],
          [0, 0, 0, 0, 1e-6, 0],
          [0, 0, 0, 0, 0, 1e-6]]
)";

// A random double with full precision, over many orders of magnitude, sometimes zero or negative zero.
double randomValue(std::mt19937_64& rng, double scale) {
  const std::uint64_t pick = rng() % 16;
  if (pick == 0) return 0.0;
  if (pick == 1) return -0.0;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-12, 3);
  return u(rng) * scale * std::pow(10.0, e(rng));
}

void fillRandomMap(std::uint64_t seed, MarkerMap* map) {
  std::mt19937_64 rng(seed);
  map->clear();
  REQUIRE(map->setName("random \"map\" \\ " + std::to_string(seed)).ok());
  REQUIRE(map->setFrame("T: anywhere, ünïcode ok").ok());
  REQUIRE(map->setVersion(static_cast<std::int64_t>(rng() % 1000000)).ok());
  const int count = 1 + static_cast<int>(rng() % 40);
  for (int i = 0; i < count; ++i) {
    MapMarker m;
    if (rng() % 5 == 0) {
      m.kind = MarkerKind::kDots;
      m.id = 1 + static_cast<int>(rng() % kMaxDots);
    } else {
      m.kind = MarkerKind::kDictionary;
      m.dictionary = static_cast<DictionaryId>(rng() % kDictionaryCount);
      m.id = static_cast<int>(rng() % static_cast<std::uint64_t>(dictionary(m.dictionary).marker_count));
    }
    m.side_m = std::abs(randomValue(rng, 0.1)) + 1e-6;  // within the format's (0, 100] m
    m.t_T_M = Eigen::Vector3d(randomValue(rng, 10), randomValue(rng, 10), randomValue(rng, 10));
    m.q_T_M = Eigen::Quaterniond(Eigen::Vector4d::Random()).normalized();
    if (rng() % 3 == 0) {
      m.has_covariance = true;
      Eigen::Matrix<double, 6, 6> a;
      for (int k = 0; k < 36; ++k) a(k) = randomValue(rng, 1e-2);
      m.cov_T_M = a * a.transpose();
      m.cov_T_M = 0.5 * (m.cov_T_M + m.cov_T_M.transpose()).eval();
    }
    (void)map->add(m);  // duplicates of (dictionary, id) or dot count are skipped
  }
}

}  // namespace

TEST_CASE("A hand-written map reads as written", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(8).ok());
  const ParseError e = parseMarkerMap(kExample, &map);
  INFO(e.message);
  REQUIRE(e.ok());
  CHECK(map.name() == "bench-board");
  CHECK(map.version() == 3);
  CHECK(map.frame() == "T: board centre, x right, y up");
  REQUIRE(map.size() == 3);

  const MapMarker& a = map.marker(0);
  CHECK(a.kind == MarkerKind::kDictionary);
  CHECK(a.dictionary == DictionaryId::DICT_6X6_250);
  CHECK(a.id == 7);
  CHECK(a.side_m == 0.05);
  CHECK(a.t_T_M == Eigen::Vector3d(0.1, 0, 0));
  CHECK_FALSE(a.has_covariance);

  const MapMarker& b = map.marker(1);
  CHECK(b.kind == MarkerKind::kDots);
  CHECK(b.id == 3);
  CHECK(b.t_T_M == Eigen::Vector3d(-0.1, 0.2, 0.001));
  // yaw 90 degrees: x of M along y of T.
  CHECK((b.T_T_M().linear().col(0) - Eigen::Vector3d::UnitY()).norm() < 1e-15);
  CHECK(map.findDots(3) == 1);

  const MapMarker& c = map.marker(2);
  CHECK(c.dictionary == DictionaryId::DICT_APRILTAG_36h11);
  REQUIRE(c.has_covariance);
  CHECK(c.cov_T_M(2, 2) == 4e-8);
  CHECK(c.cov_T_M(5, 5) == 1e-6);
  CHECK(c.cov_T_M(0, 1) == 0.0);
  // Rotated a quarter turn about x: the marker's y axis is T's z.
  CHECK((c.T_T_M().linear().col(1) - Eigen::Vector3d::UnitZ()).norm() < 1e-15);

  SECTION("Windows line ends and a document start marker read the same") {
    std::string crlf = "---\r\n";
    for (const char* p = kExample; *p; ++p) {
      if (*p == '\n') crlf += '\r';
      crlf += *p;
    }
    MarkerMap other;
    REQUIRE(other.init(8).ok());
    const ParseError e2 = parseMarkerMap(crlf, &other);
    INFO(e2.message);
    REQUIRE(e2.ok());
    CHECK(other == map);
  }
}

TEST_CASE("Round trip text -> map -> text -> map is exact", "[map]") {
  MarkerMap original;
  REQUIRE(original.init(64).ok());
  MarkerMap read;
  REQUIRE(read.init(64).ok());
  MarkerMap reread;
  REQUIRE(reread.init(64).ok());
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    fillRandomMap(seed, &original);
    const std::string text1 = formatMarkerMap(original);
    const ParseError e1 = parseMarkerMap(text1, &read);
    INFO("seed " << seed << ": " << e1.message << "\n" << text1);
    REQUIRE(e1.ok());
    REQUIRE(read == original);
    const std::string text2 = formatMarkerMap(read);
    REQUIRE(text2 == text1);
    REQUIRE(parseMarkerMap(text2, &reread).ok());
    REQUIRE(reread == read);
  }
  SECTION("the hand-written example settles after one write") {
    REQUIRE(parseMarkerMap(kExample, &read).ok());
    const std::string text = formatMarkerMap(read);
    REQUIRE(parseMarkerMap(text, &reread).ok());
    CHECK(reread == read);
    CHECK(formatMarkerMap(reread) == text);
  }
  SECTION("an empty map") {
    original.clear();
    REQUIRE(original.setName("").ok());
    const std::string text = formatMarkerMap(original);
    CHECK(text.find("markers: []") != std::string::npos);
    REQUIRE(parseMarkerMap(text, &read).ok());
    CHECK(read == original);
    CHECK(read.empty());
  }
}

TEST_CASE("The writer's text is plain YAML with the documented layout", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(4).ok());
  REQUIRE(makeGridBoard(1, 2, 0.5, 0.25, DictionaryId::DICT_4X4_50, 3, &map).ok());
  REQUIRE(map.setName("two").ok());
  REQUIRE(map.setVersion(12).ok());
  MapMarker m = MapMarker::dotted(4, 1e-8, map.poseT(0));
  m.has_covariance = true;
  m.cov_T_M.setIdentity();
  m.cov_T_M *= 2.5e-7;
  REQUIRE(map.add(m).ok());
  const std::string text = formatMarkerMap(map);
  INFO(text);
  CHECK(text.rfind("# fidpose marker map\nfidpose_map: 1\nname: \"two\"\nversion: 12\nframe: \"", 0) == 0);
  CHECK(text.find(
            "\nmarkers:\n"
            "  - {id: 3, dictionary: DICT_4X4_50, side_m: 0.5, t_m: [-0.375, 0, 0], q_wxyz: [1, 0, 0, 0]}\n"
            "  - {id: 4, dictionary: DICT_4X4_50, side_m: 0.5, t_m: [0.375, 0, 0], q_wxyz: [1, 0, 0, 0]}\n"
            "  - dots: 4\n"
            "    side_m: 1.0e-08\n"
            "    t_m: [-0.375, 0, 0]\n"
            "    q_wxyz: [1, 0, 0, 0]\n"
            "    cov: [[2.5e-07, 0, 0, 0, 0, 0],\n"
            "          [0, 2.5e-07, 0, 0, 0, 0],\n") != std::string::npos);

  SECTION("writeMarkerMap tells the size it needs and never overruns") {
    const std::size_t n = writeMarkerMap(map, nullptr, 0);
    CHECK(n == text.size());
    std::string small(20, '#');
    CHECK(writeMarkerMap(map, small.data(), 10) == n);
    CHECK(small.substr(0, 9) == text.substr(0, 9));
    CHECK(small[9] == '\0');
    CHECK(small[10] == '#');
  }
}

TEST_CASE("Reading into a scratch map keeps the old map there and the maps' storage", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(8).ok());
  MarkerMap scratch;
  REQUIRE(scratch.init(8).ok());
  REQUIRE(makeDotGridBoard(1, 2, 0.1, 0.02, 1, &map).ok());
  const MapMarker* const old_storage = &map.marker(0);
  const std::string text = kExample;
  const ParseError e = parseMarkerMap(text, &map, &scratch);  // allocates the YAML tree only
  REQUIRE(e.ok());
  CHECK(map.name() == "bench-board");
  CHECK(scratch.name() == "grid 1x2 dots");  // the previous map, for the caller to reuse or drop
  CHECK(&scratch.marker(0) == old_storage);  // swapped, not reallocated
  CHECK(map.capacity() == 8);
  CHECK(scratch.capacity() == 8);
  // A failed read overwrites the scratch map only.
  const ParseError bad = parseMarkerMap("fidpose_map: 1\nname: x\nversion: nope\n", &map, &scratch);
  CHECK(bad.code == StatusCode::kParseError);
  CHECK(map.name() == "bench-board");
}

TEST_CASE("A failed read leaves the caller's map untouched", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(8).ok());
  REQUIRE(parseMarkerMap(kExample, &map).ok());
  MarkerMap before;
  REQUIRE(before.init(8).ok());
  REQUIRE(before.copyFrom(map).ok());
  std::string broken = kExample;
  broken.replace(broken.find("side_m: 0.1"), 11, "side_m: -0.1");  // the third marker, after two good ones
  const ParseError e = parseMarkerMap(broken, &map);
  CHECK_FALSE(e.ok());
  CHECK(std::string(e.path) == "markers[2].side_m");
  CHECK(map == before);
  CHECK(map.capacity() == 8);

  SECTION("invalid arguments are refused") {
    MarkerMap no_capacity;
    CHECK(parseMarkerMap(kExample, &map, &no_capacity).code == StatusCode::kInvalidArgument);
    CHECK(parseMarkerMap(kExample, &map, &map).code == StatusCode::kInvalidArgument);
    CHECK(parseMarkerMap(kExample, nullptr).code == StatusCode::kInvalidArgument);
    CHECK(map == before);
  }
}

TEST_CASE("The map's capacity bounds what a text may hold", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(2).ok());
  const ParseError e = parseMarkerMap(kExample, &map);
  CHECK(e.code == StatusCode::kCapacityExceeded);
  CHECK(e.line == 12);
  CHECK(std::string(e.path) == "markers[2]");
  CHECK(std::string(e.message).find("capacity of 2") != std::string::npos);
  CHECK(map.empty());

  MarkerMap unsized;  // no capacity yet: read with the default one
  REQUIRE(parseMarkerMap(kExample, &unsized).ok());
  CHECK(unsized.capacity() == MarkerMap::kDefaultCapacity);
  CHECK(unsized.size() == 3);
}

}  // namespace fidpose
