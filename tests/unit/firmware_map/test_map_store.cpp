// The store file: what is written reads back identical, with its sequence; capacity is respected.
#include <catch2/catch.hpp>

#include <string>

#include "firmware/map/map_store.hpp"
#include "firmware/map/upload_map.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;

TEST_CASE("a store text reads back to the same map and sequence", "[firmware_map]") {
  MarkerMap map;
  REQUIRE(map.init(32).ok());
  REQUIRE(node::markerMapFromUpload(test::makeUpload(25, 1, 9, 12), &map).accepted());
  const std::string text = node::encodeMapStore(map, 1234567890123);
  REQUIRE_FALSE(text.empty());
  CHECK(text.rfind("fidpose_map_store 1\nsender_seq 1234567890123\nversion 12\n", 0) == 0);

  MarkerMap read;
  MarkerMap scratch;
  REQUIRE(read.init(32).ok());
  REQUIRE(scratch.init(32).ok());
  std::int64_t seq = 0;
  std::string error;
  REQUIRE(node::decodeMapStore(text, &read, &scratch, &seq, &error).ok());
  CHECK(seq == 1234567890123);
  CHECK(read == map);
  CHECK(node::encodeMapStore(read, seq) == text);
}

TEST_CASE("a store holding more markers than the map has room for is refused", "[firmware_map]") {
  MarkerMap map;
  REQUIRE(map.init(32).ok());
  REQUIRE(node::markerMapFromUpload(test::makeUpload(25, 0, 9, 12), &map).accepted());
  const std::string text = node::encodeMapStore(map, 9);
  MarkerMap small;
  MarkerMap scratch;
  REQUIRE(small.init(10).ok());
  REQUIRE(scratch.init(10).ok());
  REQUIRE(small.setVersion(3).ok());
  std::int64_t seq = -1;
  std::string error;
  CHECK(node::decodeMapStore(text, &small, &scratch, &seq, &error).code == StatusCode::kCapacityExceeded);
  CHECK(small.version() == 3);
  CHECK(seq == -1);
  CHECK_FALSE(error.empty());
}
