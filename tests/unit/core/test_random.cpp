// SPDX-License-Identifier: Apache-2.0
#include "core/random.hpp"

#include <catch2/catch.hpp>

#include <cstdint>

namespace fidpose {
namespace {

// Usable at compile time: the first SplitMix64 output from state 0.
constexpr std::uint64_t firstSplitMix64(std::uint64_t seed) { return splitMix64(seed); }
static_assert(firstSplitMix64(0) == 0xE220A8397B1DCDAFull);
static_assert(rotl64(0x8000000000000001ull, 1) == 0x3ull);
static_assert(uniformUnit(0) == 0.0 && uniformUnit(~std::uint64_t{0}) < 1.0);

TEST_CASE("SplitMix64 gives the published sequences", "[core][random]") {
  SECTION("from seed 1234567 (the reference implementation's test values)") {
    std::uint64_t state = 1234567;
    const std::uint64_t expected[] = {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                                      4593380528125082431ull, 16408922859458223821ull};
    for (std::uint64_t e : expected) CHECK(splitMix64(state) == e);
    CHECK(state == 1234567 + 5 * kSplitMix64Gamma);
  }
  SECTION("from seed 0") {
    std::uint64_t state = 0;
    CHECK(splitMix64(state) == 0xE220A8397B1DCDAFull);
    CHECK(splitMix64(state) == 0x6E789E6AA1B965F4ull);
    CHECK(splitMix64(state) == 0x06C45D188009454Full);
  }
  SECTION("mix64 is the output function of the advanced state") {
    for (std::uint64_t seed : {0ull, 1ull, 42ull, 0xFFFFFFFFFFFFFFFFull}) {
      std::uint64_t state = seed;
      CHECK(splitMix64(state) == mix64(seed + kSplitMix64Gamma));
    }
    CHECK(mix64(42) == 0xA759EA27D4727622ull);  // pinned: scene and frame seeds are mixed through it
  }
}

TEST_CASE("xoshiro256** gives the reference sequence and the seeding rule's", "[core][random]") {
  SECTION("from the state {1, 2, 3, 4} (the reference C implementation's outputs)") {
    Xoshiro256StarStar gen;
    gen.s[0] = 1, gen.s[1] = 2, gen.s[2] = 3, gen.s[3] = 4;
    const std::uint64_t expected[] = {11520ull,
                                      0ull,
                                      1509978240ull,
                                      1215971899390074240ull,
                                      1216172134540287360ull,
                                      607988272756665600ull,
                                      16172922978634559625ull,
                                      8476171486693032832ull,
                                      10595114339597558777ull,
                                      2904607092377533576ull};
    for (std::uint64_t e : expected) CHECK(gen.next() == e);
  }
  SECTION("seeded: the state is the first four SplitMix64 outputs of the seed") {
    for (std::uint64_t seed : {0ull, 7ull, 12345ull}) {
      const Xoshiro256StarStar gen(seed);
      std::uint64_t sm = seed;
      for (std::uint64_t w : gen.s) CHECK(w == splitMix64(sm));
    }
  }
  SECTION("seeded sequences (pinned: the simulator's noise and scenes are drawn from them)") {
    Xoshiro256StarStar zero(0);
    const std::uint64_t from0[] = {0x99EC5F36CB75F2B4ull, 0xBF6E1F784956452Aull, 0x1A5F849D4933E6E0ull,
                                   0x6AA594F1262D2D2Cull, 0xBBA5AD4A1F842E59ull};
    for (std::uint64_t e : from0) CHECK(zero.next() == e);
    Xoshiro256StarStar seeded42(42);
    const std::uint64_t from42[] = {0x15780B2E0C2EC716ull, 0x6104D9866D113A7Eull, 0xAE17533239E499A1ull,
                                    0xECB8AD4703B360A1ull, 0xFDE6DC7FE2EC5E64ull};
    for (std::uint64_t e : from42) CHECK(seeded42.next() == e);
  }
  SECTION("reseeding restarts the sequence; a copy continues it alike") {
    Xoshiro256StarStar a(99);
    const std::uint64_t first = a.next();
    Xoshiro256StarStar b = a;
    CHECK(a.next() == b.next());
    a.seed(99);
    CHECK(a.next() == first);
  }
}

TEST_CASE("uniformUnit maps the top 53 bits to [0, 1)", "[core][random]") {
  CHECK(uniformUnit(0) == 0.0);
  CHECK(uniformUnit(std::uint64_t{1} << 63) == 0.5);
  CHECK(uniformUnit(0x7FFull) == 0.0);  // the low 11 bits are dropped
  CHECK(uniformUnit(~std::uint64_t{0}) == 1.0 - 0x1.0p-53);
}

}  // namespace
}  // namespace fidpose
