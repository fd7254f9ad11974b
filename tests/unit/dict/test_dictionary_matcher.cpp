// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "dict/dictionary.hpp"
#include "support/alloc_counter.hpp"
#include "unit/dict/dict_test_util.hpp"

namespace fidpose {
namespace {

const Dictionary& dictAt(int i) { return dictionary(static_cast<DictionaryId>(i)); }

// Ids 0, last and up to `count` - 2 others drawn with `rng` (every id when the dictionary is small).
std::vector<int> sampleIds(const Dictionary& d, int count, std::mt19937_64& rng) {
  std::vector<int> ids;
  if (d.marker_count <= count) {
    for (int id = 0; id < d.marker_count; ++id) ids.push_back(id);
    return ids;
  }
  ids = {0, d.marker_count - 1};
  while (static_cast<int>(ids.size()) < count) {
    ids.push_back(static_cast<int>(rng() % static_cast<std::uint64_t>(d.marker_count)));
  }
  return ids;
}

// Smallest distance between rotation k of `code` and any rotation of it that is a different grid
// (bits + 1 when all four rotations are the same grid).
int selfDistance(const std::array<std::uint64_t, 4>& rot, int k, int bits) {
  int s = bits + 1;
  for (int r = 0; r < 4; ++r) {
    if (rot[r] != rot[k]) s = std::min(s, std::popcount(rot[r] ^ rot[k]));
  }
  return s;
}

}  // namespace

TEST_CASE("flipping up to the correction capacity still decodes to the id, rotation and distance", "[dict]") {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < kDictionaryCount; ++i) {
    const Dictionary& d = dictAt(i);
    INFO(d.name);
    DictionaryMatcher m;
    REQUIRE(m.init(d).ok());
    const int t = m.maxCorrection();
    const int bits = d.marker_size * d.marker_size;
    REQUIRE(t == d.max_correction_bits);
    const bool guaranteed = 2 * t < m.minimumDistance();  // every dictionary but ARUCO_ORIGINAL
    CHECK(guaranteed == (d.id != DictionaryId::DICT_ARUCO_ORIGINAL));
    const test::BruteForceMatcher reference(d);
    int trials = 0;
    int recovered = 0;
    for (int id : sampleIds(d, 80, rng)) {
      const auto rot = test::rotations(d.codes[id], d.marker_size);
      for (int k = 0; k < 4; ++k) {
        for (int f = 0; f <= t; ++f) {
          for (int rep = 0; rep < 3; ++rep) {
            const std::uint64_t observed = test::flipRandomBits(rot[k], bits, f, rng);
            const auto hit = m.match(observed);
            INFO("id " << id << " rotation " << k << " flipped " << f);
            REQUIRE(hit.has_value());
            ++trials;
            if (guaranteed) {
              REQUIRE(hit->id == id);
              REQUIRE(hit->rotation == k);
              REQUIRE(hit->distance == f);
              ++recovered;
            } else {
              // ARUCO_ORIGINAL (d_min = 0, some pairs of ids 1 bit apart, capacity 1): the nearest code may
              // be another id or, for a rotation-symmetric marker, the same grid at a lower rotation.
              REQUIRE(hit->distance <= f);
              const auto want = reference.match(observed, t);
              REQUIRE(want.has_value());
              REQUIRE(hit->id == want->id);
              REQUIRE(hit->rotation == want->rotation);
              REQUIRE(hit->distance == want->distance);
              if (hit->id == id && rot[hit->rotation] == rot[k]) {
                REQUIRE(hit->distance == f);
                ++recovered;
              }
            }
          }
        }
      }
    }
    if (guaranteed) {
      CHECK(recovered == trials);
    } else {
      // Measured: 952 of 960 single-bit flips (seed above) still give the id and its grid; the rest are
      // nearer (or as near, with a lower id) to another ARUCO_ORIGINAL marker: a property of the
      // dictionary, not of the matcher.
      CHECK(recovered >= trials * 9 / 10);
    }
  }
}

TEST_CASE("flipping more bits than the capacity never decodes to the same id and grid", "[dict]") {
  // Exact form: f > t flipped bits of rotation k of code i can never give (i, a rotation equal to k's grid),
  // whose distance is f. They can give id i at a different grid r only if f >= s - t, where s is the
  // distance between the two grids (triangle inequality). For f = t + 1 that is excluded for every
  // dictionary but ARUCO_ORIGINAL, whose codes against their own rotations are at least 2t + 2 apart.
  std::mt19937_64 rng(77);
  for (int i = 0; i < kDictionaryCount; ++i) {
    const Dictionary& d = dictAt(i);
    INFO(d.name);
    DictionaryMatcher m;
    REQUIRE(m.init(d).ok());
    const int t = m.maxCorrection();
    const int bits = d.marker_size * d.marker_size;
    for (int id : sampleIds(d, 80, rng)) {
      const auto rot = test::rotations(d.codes[id], d.marker_size);
      for (int k = 0; k < 4; ++k) {
        const int s = selfDistance(rot, k, bits);
        if (d.id != DictionaryId::DICT_ARUCO_ORIGINAL) REQUIRE(s >= 2 * t + 2);
        for (int f = t + 1; f <= std::min(bits, t + 4); ++f) {
          for (int rep = 0; rep < 4; ++rep) {
            const std::uint64_t observed = test::flipRandomBits(rot[k], bits, f, rng);
            const auto hit = m.match(observed);
            INFO("id " << id << " rotation " << k << " flipped " << f);
            if (!hit || hit->id != id) continue;
            CHECK(rot[hit->rotation] != rot[k]);
            CHECK(f >= s - t);
          }
        }
      }
    }
  }
}

TEST_CASE("match equals an exhaustive nearest search with the documented tie rule", "[dict]") {
  std::mt19937_64 rng(4242);
  for (int i = 0; i < kDictionaryCount; ++i) {
    const Dictionary& d = dictAt(i);
    const int bits = d.marker_size * d.marker_size;
    const test::BruteForceMatcher reference(d);
    for (int request : {-1, 0, 1, 2, 30}) {
      DictionaryMatcher m;
      REQUIRE(m.init(d, request).ok());
      const int t = m.maxCorrection();
      INFO(d.name << " capacity " << t);
      for (int trial = 0; trial < 300; ++trial) {
        std::uint64_t observed = rng();
        if (trial % 3 != 0) {
          // Near a code: the interesting region for correction and ties.
          const int id = static_cast<int>(rng() % static_cast<std::uint64_t>(d.marker_count));
          const auto rot = test::rotations(d.codes[id], d.marker_size);
          const int flips = static_cast<int>(rng() % static_cast<std::uint64_t>(t + 3)) % bits;
          observed = test::flipRandomBits(rot[rng() % 4], bits, flips, rng);
          if (trial % 5 == 0) observed |= ~std::uint64_t{0} << bits;  // stray high bits are ignored
        }
        const auto want = reference.match(observed, t);
        const auto got = m.match(observed);
        REQUIRE(got.has_value() == want.has_value());
        if (!want) continue;
        REQUIRE(got->id == want->id);
        REQUIRE(got->rotation == want->rotation);
        REQUIRE(got->distance == want->distance);
      }
    }
  }
}

TEST_CASE("the correction capacity follows the clamp rule", "[dict]") {
  DictionaryMatcher m;
  SECTION("default, lower and higher requests") {
    const Dictionary& d = dictionary(DictionaryId::DICT_6X6_250);  // d_min 11, default 5
    REQUIRE(m.init(d).ok());
    CHECK(m.maxCorrection() == 5);
    CHECK(m.minimumDistance() == 11);
    REQUIRE(m.init(d, 2).ok());
    CHECK(m.maxCorrection() == 2);
    REQUIRE(m.init(d, 0).ok());
    CHECK(m.maxCorrection() == 0);
    REQUIRE(m.init(d, 9).ok());
    CHECK(m.maxCorrection() == 5);
  }
  SECTION("a default below the safe bound can be raised up to floor((d_min - 1) / 2)") {
    Dictionary d = dictionary(DictionaryId::DICT_7X7_50);  // d_min 19
    d.max_correction_bits = 2;
    REQUIRE(m.init(d, 7).ok());
    CHECK(m.maxCorrection() == 7);
    REQUIRE(m.init(d, 20).ok());
    CHECK(m.maxCorrection() == 9);
  }
  SECTION("ARUCO_ORIGINAL keeps its default of 1 although d_min is 0") {
    const Dictionary& d = dictionary(DictionaryId::DICT_ARUCO_ORIGINAL);
    REQUIRE(m.init(d, 3).ok());
    CHECK(m.maxCorrection() == 1);
    REQUIRE(m.init(d, 0).ok());
    CHECK(m.maxCorrection() == 0);
  }
}

TEST_CASE("a matcher rejects malformed dictionaries and keeps its previous state", "[dict]") {
  DictionaryMatcher m;
  CHECK_FALSE(m.match(0).has_value());  // not initialised: no match, no crash
  REQUIRE(m.init(dictionary(DictionaryId::DICT_4X4_50)).ok());
  const std::uint64_t code0 = dictionary(DictionaryId::DICT_4X4_50).codes[0];

  const std::uint64_t codes[] = {0x1, 0x2};
  Dictionary bad{DictionaryId::DICT_4X4_50, "bad", 9, 2, 0, codes};
  CHECK(m.init(bad).code == StatusCode::kInvalidArgument);  // marker size
  bad.marker_size = 4;
  bad.marker_count = 0;
  CHECK(m.init(bad).code == StatusCode::kInvalidArgument);  // no codes
  bad.marker_count = 2;
  bad.codes = nullptr;
  CHECK(m.init(bad).code == StatusCode::kInvalidArgument);
  const std::uint64_t wide[] = {0x1, 0x10000};
  bad.codes = wide;
  CHECK(m.init(bad).code == StatusCode::kInvalidArgument);  // bits beyond 16
  bad.codes = codes;
  bad.max_correction_bits = -1;
  CHECK(m.init(bad).code == StatusCode::kInvalidArgument);

  CHECK(m.dict() == &dictionary(DictionaryId::DICT_4X4_50));
  CHECK(m.maxCorrection() == 1);
  const auto hit = m.match(code0 ^ 0x8);
  REQUIRE(hit.has_value());
  CHECK(hit->id == 0);
  CHECK(hit->distance == 1);
}

TEST_CASE("custom dictionaries: duplicates, symmetric codes and the linear-scan fallback", "[dict]") {
  std::mt19937_64 rng(9);
  SECTION("8x8 codes with a capacity too large for the multi-index search") {
    std::vector<std::uint64_t> codes(40);
    for (auto& c : codes) c = rng();
    codes[7] = 0;         // all black: all four rotations are the same grid
    codes[8] = codes[3];  // a duplicate: ties go to the lower id
    codes[9] = ~std::uint64_t{0};
    const Dictionary d{DictionaryId::DICT_4X4_50, "custom", 8, 40, 20, codes.data()};
    DictionaryMatcher m;
    REQUIRE(m.init(d).ok());
    CHECK(m.minimumDistance() == 0);
    CHECK(m.maxCorrection() == 20);
    const test::BruteForceMatcher reference(d);
    const auto dup = m.match(codes[3]);
    REQUIRE(dup.has_value());
    CHECK(dup->id == 3);
    CHECK(dup->rotation == 0);
    const auto black = m.match(0x3);
    REQUIRE(black.has_value());
    CHECK(black->id == 7);
    CHECK(black->rotation == 0);
    CHECK(black->distance == 2);
    for (int trial = 0; trial < 2000; ++trial) {
      const int flips = static_cast<int>(rng() % 24);
      const std::uint64_t observed = test::flipRandomBits(codes[rng() % 40], 64, flips, rng);
      const auto want = reference.match(observed, 20);
      const auto got = m.match(observed);
      REQUIRE(got.has_value() == want.has_value());
      if (!want) continue;
      REQUIRE(got->id == want->id);
      REQUIRE(got->rotation == want->rotation);
      REQUIRE(got->distance == want->distance);
    }
  }
  SECTION("1x1 codes") {
    const std::uint64_t codes[] = {0, 1};
    const Dictionary d{DictionaryId::DICT_4X4_50, "tiny", 1, 2, 0, codes};
    DictionaryMatcher m;
    REQUIRE(m.init(d).ok());
    CHECK(m.match(1).value_or(CodeMatch{}).id == 1);
    CHECK(m.match(2).value_or(CodeMatch{}).id == 0);  // only the low n*n bits count
  }
}

TEST_CASE("match allocates nothing", "[dict]") {
  if (!test::allocationCountingActive()) {
    WARN("skipped: allocation counting is not active in this build");
    return;
  }
  std::mt19937_64 rng(5);
  std::vector<DictionaryMatcher> matchers(kDictionaryCount);
  for (int i = 0; i < kDictionaryCount; ++i) REQUIRE(matchers[i].init(dictAt(i)).ok());
  std::vector<std::uint64_t> words(4000);
  for (auto& w : words) w = rng();
  std::uint64_t sink = 0;
  test::AllocationScope scope;
  for (const DictionaryMatcher& m : matchers) {
    for (std::uint64_t w : words) {
      if (const auto hit = m.match(w)) sink += static_cast<std::uint64_t>(hit->id);
      if (const auto hit = m.match(w & 0xff)) sink += static_cast<std::uint64_t>(hit->id);
    }
  }
  const std::uint64_t allocations = scope.count();
  CHECK(allocations == 0);
  CHECK(sink < ~std::uint64_t{0});
}

}  // namespace fidpose
