// SPDX-License-Identifier: Apache-2.0
#include "map/grid_board.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "map/map_yaml.hpp"

namespace fidpose {
namespace {

struct Extent {
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9, max_abs_z = 0;
};

Extent extent(const MarkerMap& map) {
  Extent e;
  for (std::size_t i = 0; i < map.size(); ++i) {
    for (const Eigen::Vector3d& c : map.cornersT(i)) {
      e.min_x = std::min(e.min_x, c.x());
      e.max_x = std::max(e.max_x, c.x());
      e.min_y = std::min(e.min_y, c.y());
      e.max_y = std::max(e.max_y, c.y());
      e.max_abs_z = std::max(e.max_abs_z, std::abs(c.z()));
    }
  }
  return e;
}

}  // namespace

TEST_CASE("A grid board has its markers row-major from the top-left with the expected corners", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(32).ok());
  // 2 rows x 3 cols, side 40 mm, gap 10 mm: 140 mm x 90 mm of markers.
  REQUIRE(makeGridBoard(2, 3, 0.04, 0.01, DictionaryId::DICT_4X4_50, 10, &map).ok());
  REQUIRE(map.size() == 6);
  CHECK(map.name() == "grid 2x3 DICT_4X4_50");
  for (int k = 0; k < 6; ++k) {
    CHECK(map.find(DictionaryId::DICT_4X4_50, 10 + k) == k);
    CHECK(map.marker(static_cast<std::size_t>(k)).side_m == 0.04);
    CHECK(map.marker(static_cast<std::size_t>(k)).q_T_M.coeffs() == Eigen::Quaterniond::Identity().coeffs());
  }

  SECTION("origin at the centre") {
    const Extent e = extent(map);
    CHECK(e.min_x == Approx(-0.07).margin(1e-15));
    CHECK(e.max_x == Approx(0.07).margin(1e-15));
    CHECK(e.min_y == Approx(-0.045).margin(1e-15));
    CHECK(e.max_y == Approx(0.045).margin(1e-15));
    CHECK(e.max_abs_z == 0.0);
    // id 10: top-left marker; its printed top-left corner is the board's top-left corner.
    const auto& tl = map.cornersT(0);
    CHECK((tl[0] - Eigen::Vector3d(-0.07, 0.045, 0)).norm() < 1e-15);
    CHECK((tl[2] - Eigen::Vector3d(-0.03, 0.005, 0)).norm() < 1e-15);
    // id 12: top-right; id 13: bottom-left, whose bottom-left corner is the board's.
    CHECK((map.cornersT(2)[1] - Eigen::Vector3d(0.07, 0.045, 0)).norm() < 1e-15);
    CHECK((map.cornersT(3)[3] - Eigen::Vector3d(-0.07, -0.045, 0)).norm() < 1e-15);
    // Neighbours are one pitch apart.
    CHECK((map.marker(1).t_T_M - map.marker(0).t_T_M - Eigen::Vector3d(0.05, 0, 0)).norm() < 1e-15);
    CHECK((map.marker(3).t_T_M - map.marker(0).t_T_M - Eigen::Vector3d(0, -0.05, 0)).norm() < 1e-15);
  }
  SECTION("origin at the bottom-left corner") {
    REQUIRE(
        makeGridBoard(2, 3, 0.04, 0.01, DictionaryId::DICT_4X4_50, 10, &map, BoardOrigin::kBottomLeft).ok());
    const Extent e = extent(map);
    CHECK(e.min_x == Approx(0.0).margin(1e-15));
    CHECK(e.min_y == Approx(0.0).margin(1e-15));
    CHECK(e.max_x == Approx(0.14).margin(1e-15));
    CHECK(e.max_y == Approx(0.09).margin(1e-15));
    CHECK(map.cornersT(3)[3].norm() < 1e-15);  // id 13's BL corner is the origin
  }
  SECTION("a grid board survives the file format exactly") {
    const std::string text = formatMarkerMap(map);
    MarkerMap read;
    REQUIRE(read.init(32).ok());
    REQUIRE(parseMarkerMap(text, &read).ok());
    CHECK(read == map);
  }
}

TEST_CASE("A dot board numbers its markers by dot count", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  REQUIRE(makeDotGridBoard(3, 3, 0.08, 0.02, 1, &map).ok());
  REQUIRE(map.size() == 9);
  for (int k = 1; k <= 9; ++k) {
    REQUIRE(map.findDots(k) == k - 1);
    CHECK(map.marker(static_cast<std::size_t>(k - 1)).kind == MarkerKind::kDots);
  }
  CHECK(map.marker(4).t_T_M.norm() == 0.0);  // 5 dots in the middle
  const Extent e = extent(map);
  CHECK(e.max_x == Approx(0.14).margin(1e-15));
  CHECK(e.min_y == Approx(-0.14).margin(1e-15));
  CHECK((map.cornersT(0)[0] - Eigen::Vector3d(-0.14, 0.14, 0)).norm() < 1e-15);

  REQUIRE(makeDotGridBoard(1, 2, 0.1, 0.0, 8, &map).ok());
  CHECK(map.size() == 2);
  CHECK(map.findDots(9) == 1);
  // No gap: neighbouring squares share an edge.
  CHECK((map.cornersT(0)[1] - map.cornersT(1)[0]).norm() < 1e-15);
}

TEST_CASE("Board parameters are checked and a refused board leaves the map as it was", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(8).ok());
  REQUIRE(makeDotGridBoard(1, 2, 0.1, 0.01, 1, &map).ok());
  const auto unchanged = [&] {
    CHECK(map.size() == 2);
    CHECK(map.findDots(2) == 1);
  };
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(makeGridBoard(0, 3, 0.05, 0.01, DictionaryId::DICT_4X4_50, 0, &map).code ==
        StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(2, -1, 0.05, 0.01, DictionaryId::DICT_4X4_50, 0, &map).code ==
        StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(2, 2, 0.0, 0.01, DictionaryId::DICT_4X4_50, 0, &map).code ==
        StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(2, 2, inf, 0.01, DictionaryId::DICT_4X4_50, 0, &map).code ==
        StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(2, 2, 0.05, -0.01, DictionaryId::DICT_4X4_50, 0, &map).code ==
        StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(2, 2, 0.05, std::nan(""), DictionaryId::DICT_4X4_50, 0, &map).code ==
        StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(2, 2, 0.05, 0.01, DictionaryId::DICT_4X4_50, 47, &map).code ==
        StatusCode::kInvalidArgument);  // ids 47..50, DICT_4X4_50 ends at 49
  CHECK(makeGridBoard(2, 2, 0.05, 0.01, DictionaryId::DICT_4X4_50, -1, &map).code ==
        StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(3, 3, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, &map).code ==
        StatusCode::kCapacityExceeded);
  CHECK(makeDotGridBoard(2, 3, 0.05, 0.01, 5, &map).code == StatusCode::kInvalidArgument);  // 5..10 dots
  CHECK(makeDotGridBoard(1, 1, 0.05, 0.01, 0, &map).code == StatusCode::kInvalidArgument);
  CHECK(makeGridBoard(1, 1, 0.05, 0.01, DictionaryId::DICT_4X4_50, 0, nullptr).code ==
        StatusCode::kInvalidArgument);
  unchanged();
  REQUIRE(makeGridBoard(2, 2, 0.05, 0.01, DictionaryId::DICT_4X4_50, 46, &map).ok());  // ids 46..49
  CHECK(map.find(DictionaryId::DICT_4X4_50, 49) == 3);
}

}  // namespace fidpose
