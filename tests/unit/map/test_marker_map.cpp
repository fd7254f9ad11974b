// SPDX-License-Identifier: Apache-2.0
#include "map/marker_map.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "support/alloc_counter.hpp"

namespace fidpose {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double angle_rad, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

MapMarker coded(DictionaryId d, int id) {
  return MapMarker::coded(d, id, 0.05, Eigen::Isometry3d::Identity());
}

}  // namespace

TEST_CASE("MarkerMap finds markers by dictionary id and by dot count", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(16).ok());
  REQUIRE(map.add(coded(DictionaryId::DICT_6X6_250, 7)).ok());
  REQUIRE(map.add(coded(DictionaryId::DICT_4X4_50, 7)).ok());  // same id, other dictionary
  REQUIRE(map.add(MapMarker::dotted(3, 0.08, Eigen::Isometry3d::Identity())).ok());
  REQUIRE(map.add(coded(DictionaryId::DICT_6X6_250, 0)).ok());
  REQUIRE(map.size() == 4);

  CHECK(map.find(DictionaryId::DICT_6X6_250, 7) == 0);
  CHECK(map.find(DictionaryId::DICT_4X4_50, 7) == 1);
  CHECK(map.findDots(3) == 2);
  CHECK(map.find(DictionaryId::DICT_6X6_250, 0) == 3);
  CHECK(map.find(MarkerKind::kDots, DictionaryId::DICT_ARUCO_ORIGINAL, 3) == 2);
  CHECK(map.find(MarkerKind::kDictionary, DictionaryId::DICT_4X4_50, 7) == 1);

  SECTION("absent keys give -1") {
    CHECK(map.find(DictionaryId::DICT_6X6_250, 8) == -1);
    CHECK(map.find(DictionaryId::DICT_5X5_50, 7) == -1);
    CHECK(map.find(DictionaryId::DICT_6X6_250, -1) == -1);
    CHECK(map.find(DictionaryId::DICT_6X6_250, 1 << 20) == -1);
    CHECK(map.findDots(4) == -1);
    CHECK(map.findDots(0) == -1);
    CHECK(map.findDots(10) == -1);
    CHECK(map.find(MarkerKind::kDictionary, DictionaryId::DICT_6X6_250, 3) == -1);  // 3 is a dot count
  }
  SECTION("a dot marker's dictionary field plays no part") {
    MapMarker m = MapMarker::dotted(5, 0.08, Eigen::Isometry3d::Identity());
    m.dictionary = DictionaryId::DICT_APRILTAG_36h11;
    REQUIRE(map.add(m).ok());
    CHECK(map.findDots(5) == 4);
    MapMarker again = MapMarker::dotted(5, 0.08, Eigen::Isometry3d::Identity());
    CHECK_FALSE(map.add(again).ok());
  }
  SECTION("clear keeps the capacity") {
    map.clear();
    CHECK(map.empty());
    CHECK(map.capacity() == 16);
    CHECK(map.find(DictionaryId::DICT_6X6_250, 7) == -1);
  }
}

TEST_CASE("MarkerMap lookups agree with a linear search over a full map", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(MarkerMap::kDefaultCapacity).ok());
  std::mt19937_64 rng(42);
  std::vector<std::pair<int, int>> added;  // (dictionary, id)
  while (map.size() < map.capacity()) {
    const int d = static_cast<int>(rng() % kDictionaryCount);
    const int id = static_cast<int>(
        rng() % static_cast<std::uint64_t>(dictionary(static_cast<DictionaryId>(d)).marker_count));
    const Status s = map.add(coded(static_cast<DictionaryId>(d), id));
    if (s.ok()) added.emplace_back(d, id);
  }
  REQUIRE(added.size() == MarkerMap::kDefaultCapacity);
  CHECK(map.add(coded(DictionaryId::DICT_APRILTAG_36h11, 0)).code == StatusCode::kCapacityExceeded);
  for (int trial = 0; trial < 20000; ++trial) {
    const int d = static_cast<int>(rng() % kDictionaryCount);
    const int id = static_cast<int>(rng() % 1100);
    int expected = -1;
    for (std::size_t i = 0; i < added.size(); ++i) {
      if (added[i].first == d && added[i].second == id) expected = static_cast<int>(i);
    }
    REQUIRE(map.find(static_cast<DictionaryId>(d), id) == expected);
  }
  for (std::size_t i = 0; i < added.size(); ++i) {
    REQUIRE(map.find(static_cast<DictionaryId>(added[i].first), added[i].second) == static_cast<int>(i));
  }
}

TEST_CASE("MarkerMap refuses invalid markers, duplicates and overflow, and stays unchanged", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(2).ok());
  REQUIRE(map.add(coded(DictionaryId::DICT_6X6_250, 7)).ok());
  REQUIRE(map.add(MapMarker::dotted(2, 0.1, Eigen::Isometry3d::Identity())).ok());
  const auto refused = [&](const MapMarker& m, StatusCode code) {
    const Status s = map.add(m);
    CHECK(s.code == code);
    CHECK(s.detail != nullptr);
    CHECK(map.size() == 2);
  };
  SECTION("duplicates") {
    MarkerMap wide;
    REQUIRE(wide.init(8).ok());
    REQUIRE(wide.add(coded(DictionaryId::DICT_6X6_250, 7)).ok());
    REQUIRE(wide.add(MapMarker::dotted(2, 0.1, Eigen::Isometry3d::Identity())).ok());
    CHECK(wide.add(coded(DictionaryId::DICT_6X6_250, 7)).code == StatusCode::kInvalidArgument);
    CHECK(wide.add(MapMarker::dotted(2, 0.2, Eigen::Isometry3d::Identity())).code ==
          StatusCode::kInvalidArgument);
    CHECK(wide.size() == 2);
  }
  SECTION("a full map") { refused(coded(DictionaryId::DICT_6X6_250, 8), StatusCode::kCapacityExceeded); }
  SECTION("values the schema forbids") {
    MapMarker m = coded(DictionaryId::DICT_6X6_250, 250);
    refused(m, StatusCode::kInvalidArgument);
    CHECK(std::string(checkMarker(m).field) == "id");
    m = coded(DictionaryId::DICT_6X6_250, 9);
    m.side_m = 0.0;
    CHECK(std::string(checkMarker(m).field) == "side_m");
    m.side_m = std::numeric_limits<double>::infinity();
    CHECK(std::string(checkMarker(m).field) == "side_m");
    m.side_m = 1e300;  // bounded as in a map file (an upload or a builder's marker too)
    CHECK(std::string(checkMarker(m).field) == "side_m");
    m.side_m = 100.0;
    CHECK(checkMarker(m).ok());
    m.side_m = 0.05;
    m.t_T_M.y() = std::nan("");
    CHECK(std::string(checkMarker(m).field) == "t_m");
    m.t_T_M.y() = -1e308;
    CHECK(std::string(checkMarker(m).field) == "t_m");
    refused(m, StatusCode::kInvalidArgument);
    m.t_T_M.y() = -1e4;
    CHECK(checkMarker(m).ok());
    m.t_T_M.y() = 0.0;
    m.q_T_M = Eigen::Quaterniond(1.0 + 2e-6, 0, 0, 0);
    CHECK(std::string(checkMarker(m).field) == "q_wxyz");
    m.q_T_M = Eigen::Quaterniond::Identity();
    m.has_covariance = true;
    m.cov_T_M.setIdentity();
    CHECK(checkMarker(m).ok());
    m.cov_T_M(0, 1) = 1e-3;
    CHECK(std::string(checkMarker(m).field) == "cov");
    m.cov_T_M(0, 1) = 0.0;
    m.cov_T_M(4, 4) = -1e-9;
    CHECK(std::string(checkMarker(m).field) == "cov");
    CHECK(std::string(checkMarker(MapMarker::dotted(10, 0.1, Eigen::Isometry3d::Identity())).field) ==
          "dots");
    CHECK(std::string(checkMarker(MapMarker::dotted(0, 0.1, Eigen::Isometry3d::Identity())).field) == "dots");
  }
}

TEST_CASE("MarkerMap keeps unit quaternions as given and normalises nearly unit ones", "[map]") {
  MarkerMap map;
  REQUIRE(map.init(4).ok());
  const Eigen::Isometry3d T = pose(0.1, -0.2, 0.3, 0.7, Eigen::Vector3d(1, 2, 3));
  MapMarker exact = MapMarker::coded(DictionaryId::DICT_6X6_250, 1, 0.05, T);
  REQUIRE(map.add(exact).ok());
  CHECK(map.marker(0).q_T_M.coeffs() == exact.q_T_M.coeffs());

  MapMarker near = exact;
  near.id = 2;
  near.q_T_M.coeffs() *= 1.0 + 9e-7;
  REQUIRE(map.add(near).ok());
  CHECK(map.marker(1).q_T_M.norm() == Approx(1.0).epsilon(1e-15));
  // Normalising once more leaves it alone: no drift between reads of the same map.
  MarkerMap again;
  REQUIRE(again.init(1).ok());
  REQUIRE(again.add(map.marker(1)).ok());
  CHECK(again.marker(0).q_T_M.coeffs() == map.marker(1).q_T_M.coeffs());
}

TEST_CASE("Marker corners follow the marker frame convention in the target frame", "[map]") {
  const auto cM = markerCornersM(0.1);
  CHECK(cM[0] == Eigen::Vector3d(-0.05, 0.05, 0));   // TL
  CHECK(cM[1] == Eigen::Vector3d(0.05, 0.05, 0));    // TR
  CHECK(cM[2] == Eigen::Vector3d(0.05, -0.05, 0));   // BR
  CHECK(cM[3] == Eigen::Vector3d(-0.05, -0.05, 0));  // BL

  MarkerMap map;
  REQUIRE(map.init(2).ok());
  // A quarter turn about z: the printed top-left corner goes to -x, -y of the centre... i.e. R * (-h, h).
  const Eigen::Isometry3d T = pose(1.0, 2.0, 3.0, M_PI / 2, Eigen::Vector3d::UnitZ());
  REQUIRE(map.add(MapMarker::coded(DictionaryId::DICT_6X6_250, 3, 0.1, T)).ok());
  const auto& c = map.cornersT(0);
  const Eigen::Vector3d expected[4] = {
      {0.95, 1.95, 3.0}, {0.95, 2.05, 3.0}, {1.05, 2.05, 3.0}, {1.05, 1.95, 3.0}};
  for (int k = 0; k < 4; ++k) CHECK((c[k] - expected[k]).norm() < 1e-12);
  CHECK((map.poseT(0).matrix() - T.matrix()).norm() < 1e-15);
  const auto free_corners = markerCornersT(map.marker(0));
  for (int k = 0; k < 4; ++k) CHECK(free_corners[k] == c[k]);
  // The marker's normal (z of M) in T is the third column of R_T_M, and the corners go clockwise around it
  // as printed: (TR - TL) x (BL - TL) points along -z of M.
  const Eigen::Vector3d n = (c[1] - c[0]).cross(c[3] - c[0]).normalized();
  CHECK((n + T.linear().col(2)).norm() < 1e-12);
}

TEST_CASE("MarkerMap lookups and adds after init allocate nothing", "[map]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  MarkerMap map;
  REQUIRE(map.init(64).ok());
  MarkerMap other;
  REQUIRE(other.init(64).ok());
  int found = 0;
  const test::AllocationScope scope;
  for (int id = 0; id < 60; ++id) (void)map.add(coded(DictionaryId::DICT_5X5_100, id));
  for (int round = 0; round < 100; ++round) {
    for (int id = 0; id < 100; ++id) found += map.find(DictionaryId::DICT_5X5_100, id) >= 0 ? 1 : 0;
    found += map.findDots(round % 10) >= 0 ? 1 : 0;
  }
  (void)other.copyFrom(map);
  map.swap(other);
  CHECK(scope.count() == 0);
  CHECK(found == 6000);
}

TEST_CASE("MarkerMap metadata, init, swap and copy", "[map]") {
  MarkerMap map;
  CHECK(map.capacity() == 0);
  CHECK(map.init(0).code == StatusCode::kInvalidArgument);
  CHECK(map.init(MarkerMap::kMaxCapacity + 1).code == StatusCode::kInvalidArgument);
  REQUIRE(map.init(4).ok());
  CHECK(map.setName("bench-board").ok());
  CHECK(map.setFrame("board centre").ok());
  CHECK(map.setVersion(3).ok());
  CHECK(map.setVersion(-1).code == StatusCode::kInvalidArgument);
  CHECK(map.setName(std::string(MarkerMap::kMaxNameLength + 1, 'x')).code == StatusCode::kInvalidArgument);
  CHECK(map.setName("tab\there").code == StatusCode::kInvalidArgument);
  CHECK(map.setFrame("caf\xc3\xa9 \xe2\x9c\x93").ok());                 // UTF-8 text
  CHECK(map.setName("caf\xe9").code == StatusCode::kInvalidArgument);   // not UTF-8
  CHECK(map.setName("\xc2\x85").code == StatusCode::kInvalidArgument);  // C1 control (NEL)
  CHECK(map.setFrame("a\xe2\x80\xa8"
                     "b")
            .code == StatusCode::kInvalidArgument);                      // line separator
  CHECK(map.setFrame("\xc0\xaf").code == StatusCode::kInvalidArgument);  // overlong '/'
  CHECK(map.setFrame(std::string(MarkerMap::kMaxFrameLength, 'f')).ok());
  CHECK(map.setFrame("board centre").ok());
  CHECK(map.name() == "bench-board");
  CHECK(map.version() == 3);
  REQUIRE(map.add(coded(DictionaryId::DICT_6X6_250, 1)).ok());

  MarkerMap small;
  REQUIRE(small.init(1).ok());
  REQUIRE(small.add(coded(DictionaryId::DICT_6X6_250, 9)).ok());
  REQUIRE(map.add(coded(DictionaryId::DICT_6X6_250, 2)).ok());
  CHECK(small.copyFrom(map).code == StatusCode::kCapacityExceeded);
  CHECK(small.marker(0).id == 9);

  MarkerMap copy;
  REQUIRE(copy.init(8).ok());
  REQUIRE(copy.copyFrom(map).ok());
  CHECK(copy == map);
  CHECK(copy.find(DictionaryId::DICT_6X6_250, 2) == 1);
  REQUIRE(copy.add(coded(DictionaryId::DICT_6X6_250, 3)).ok());
  CHECK_FALSE(copy == map);

  map.swap(small);
  CHECK(map.capacity() == 1);
  CHECK(map.marker(0).id == 9);
  CHECK(small.name() == "bench-board");
  CHECK(small.find(DictionaryId::DICT_6X6_250, 2) == 1);
}

}  // namespace fidpose
