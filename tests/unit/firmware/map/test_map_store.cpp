// SPDX-License-Identifier: Apache-2.0
// The store's generation file and its replay floors: what is written reads back identical; every damage is
// refused by name; floors only rise.
#include <catch2/catch.hpp>

#include <string>

#include "firmware/map/map_store.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;

namespace {

node::StoreGeneration sampleGeneration() {
  platform::HmacKey key;
  test::makeKey(0x42, &key);
  const std::vector<std::uint8_t> bytes = test::signUpload(test::makeUpload(25, 1, 1234567890123, 12), key);
  node::StoreGeneration g;
  g.generation = 7;
  g.floors.raiseAll(1000);
  REQUIRE(g.floors.raise(2, 99999999999999));
  REQUIRE(g.floors.raise(1, 1234567890123));
  g.upload_key_id = 1;
  g.upload_seq = 1234567890123;
  g.upload.assign(bytes.begin(), bytes.end());
  return g;
}

std::string decodeError(const std::string& bytes) {
  node::StoreGeneration out;
  out.generation = 99;
  std::string error;
  const Status s = node::decodeStoreGeneration(bytes, &out, &error);
  CHECK_FALSE(s.ok());
  CHECK(out.generation == 99);  // unchanged on failure
  return error;
}

}  // namespace

TEST_CASE("a store generation reads back to the same upload floors and sequence", "[firmware_map]") {
  const node::StoreGeneration g = sampleGeneration();
  const std::string text = node::encodeStoreGeneration(g);
  REQUIRE_FALSE(text.empty());
  CHECK(text.rfind("fidpose_map_store 2\ngeneration 7\nfloor_all 1000\nfloor 1 1234567890123\n"
                   "floor 2 99999999999999\nupload 1 1234567890123 ",
                   0) == 0);
  node::StoreGeneration read;
  std::string error;
  REQUIRE(node::decodeStoreGeneration(text, &read, &error).ok());
  CHECK(read == g);
  CHECK(node::encodeStoreGeneration(read) == text);

  SECTION("an empty (provisioned) generation") {
    node::StoreGeneration empty;
    empty.generation = 1;
    empty.floors.raiseAll(5);
    REQUIRE(node::decodeStoreGeneration(node::encodeStoreGeneration(empty), &read, &error).ok());
    CHECK(read == empty);
  }
}

TEST_CASE("a damaged store generation is refused naming the damage", "[firmware_map]") {
  const std::string good = node::encodeStoreGeneration(sampleGeneration());
  const std::size_t header_end = good.find("\n\n");
  REQUIRE(header_end != std::string::npos);
  SECTION("a flipped bit in the upload") {
    std::string text = good;
    text[text.size() - 40] ^= 0x10;
    CHECK(decodeError(text).find("upload_sha256 does not match") != std::string::npos);
  }
  SECTION("a flipped bit in a floor") {
    std::string text = good;
    text[good.find("floor_all 1000") + 10] ^= 0x01;  // 1000 -> 0000
    CHECK(decodeError(text).find("header_sha256 does not match") != std::string::npos);
  }
  SECTION("cut short") {
    CHECK(decodeError(good.substr(0, good.size() - 100)).find("header says") != std::string::npos);
  }
  SECTION("cut inside the header") {
    CHECK(decodeError(good.substr(0, header_end / 2)).find("no header_sha256") != std::string::npos);
  }
  SECTION("empty") { CHECK(decodeError("").find("first line") != std::string::npos); }
  SECTION("the format of another release") {
    std::string text = good;
    text[18] = '1';
    CHECK(decodeError(text).find("header_sha256") != std::string::npos);
  }
}

TEST_CASE("sequence floors only rise and keep a floor per key id", "[firmware_map]") {
  node::SequenceFloors f;
  CHECK(f.floorOf(1) == 0);
  f.raiseAll(100);
  REQUIRE(f.raise(1, 500));
  REQUIRE(f.raise(2, 50));  // below the common floor: no entry
  CHECK(f.size() == 1);
  CHECK(f.floorOf(1) == 500);
  CHECK(f.floorOf(2) == 100);
  CHECK(f.floorOf(77) == 100);
  REQUIRE(f.raise(1, 400));  // never lowers
  CHECK(f.floorOf(1) == 500);

  node::SequenceFloors g;
  REQUIRE(g.raise(2, 900));
  REQUIRE(g.raise(1, 450));
  f.merge(g);
  CHECK(f.floorOf(1) == 500);
  CHECK(f.floorOf(2) == 900);
  CHECK(f.allKeys() == 100);

  SECTION("a full table refuses a new key id and changes nothing") {
    node::SequenceFloors full;
    for (int k = 0; k < static_cast<int>(node::SequenceFloors::kMaxKeys); ++k)
      REQUIRE(full.raise(k + 10, 1000 + k));
    const node::SequenceFloors before = full;
    CHECK_FALSE(full.raise(3, 5000));
    CHECK(full == before);
    CHECK(full.raise(10, 5000));  // a key id it has still rises
    // A merge that finds no room is stricter, never looser.
    node::SequenceFloors other;
    REQUIRE(other.raise(3, 7000));
    full.merge(other);
    CHECK(full.floorOf(3) >= 7000);
    CHECK(full.floorOf(10) >= 5000);
  }
}
