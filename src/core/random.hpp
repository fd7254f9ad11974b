// SPDX-License-Identifier: Apache-2.0
#pragma once

// The project's pseudo-random bits, written once: SplitMix64 and xoshiro256**. Header-only, constexpr,
// no allocation, no state outside the caller's. The same seed gives the same numbers on every platform,
// compiler and standard library (unlike <random>'s distributions), which is what the fixed seeds of the
// tests, the benchmarks and the simulator rely on. Not for cryptography.
//
//     std::uint64_t state = seed;
//     const std::uint64_t a = splitMix64(state);   // a well-mixed 64-bit value; state advanced
//     Xoshiro256StarStar gen(seed);                // state filled by SplitMix64 from seed
//     const double u = uniformUnit(gen.next());    // uniform in [0, 1)

#include <cstdint>

namespace fidpose {

/// SplitMix64's increment, the odd integer nearest 2^64 / phi (Steele, Lea, Flood 2014).
inline constexpr std::uint64_t kSplitMix64Gamma = 0x9E3779B97F4A7C15ull;

/// SplitMix64's output function (the finaliser of Steele, Lea, Flood 2014, "Fast splittable pseudorandom
/// number generators", OOPSLA; the constants are Stafford's "Mix13" variant of MurmurHash3's fmix64): a
/// stateless bijective 64-bit mix of `z`, for deterministic hashing of seeds and coordinates.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// One SplitMix64 step: adds kSplitMix64Gamma to `state` and returns mix64 of the new state. Any state
/// (0 included) is valid; from state 0 the first outputs are 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4.
constexpr std::uint64_t splitMix64(std::uint64_t& state) {
  state += kSplitMix64Gamma;
  return mix64(state);
}

/// Rotates the 64 bits of `x` left by `k` (1..63).
constexpr std::uint64_t rotl64(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/// The uniform double in [0, 1) of a 64-bit draw: its top 53 bits times 2^-53 (every value a multiple
/// of 2^-53; Vigna's recommended conversion).
constexpr double uniformUnit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// xoshiro256** 1.0 (Blackman, Vigna 2021, "Scrambled linear pseudorandom number generators", ACM TOMS
/// 47(4)): 256 bits of state, period 2^256 - 1, output rotl(s1 * 5, 7) * 9; shift 17, rotation 45.
///
/// Seeding rule: the four state words are the first four SplitMix64 outputs from the seed (the authors'
/// recommendation), so every 64-bit seed, 0 included, gives a valid (not all-zero) state.
/// Plain data (the state is public), so that a hot loop can copy it into locals and back.
struct Xoshiro256StarStar {
  std::uint64_t s[4] = {0, 0, 0, 0};

  /// Unseeded: all-zero state (invalid; seed() or assign `s` before drawing).
  constexpr Xoshiro256StarStar() = default;
  /// Seeded by the rule above.
  constexpr explicit Xoshiro256StarStar(std::uint64_t seed_value) { seed(seed_value); }

  /// Refills the state from `seed_value` by the rule above.
  constexpr void seed(std::uint64_t seed_value) {
    std::uint64_t sm = seed_value;
    for (std::uint64_t& w : s) w = splitMix64(sm);
  }

  /// The next 64 random bits; advances the state.
  constexpr std::uint64_t next() {
    const std::uint64_t result = rotl64(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl64(s[3], 45);
    return result;
  }
};

}  // namespace fidpose
