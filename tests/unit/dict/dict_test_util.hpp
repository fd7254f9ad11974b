// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "dict/dictionary.hpp"

namespace fidpose::test {

/// The four rotations rot90(code, k), k = 0..3, of one code.
inline std::array<std::uint64_t, 4> rotations(std::uint64_t code, int n) {
  std::array<std::uint64_t, 4> r{code, 0, 0, 0};
  for (int k = 1; k < 4; ++k) r[k] = rotateCode90(r[k - 1], n);
  return r;
}

/// The reference answer of DictionaryMatcher::match by exhaustive search: smallest distance over all ids
/// and rotations, ties to the lowest id, then the lowest rotation; nothing beyond `capacity`.
class BruteForceMatcher {
 public:
  explicit BruteForceMatcher(const Dictionary& d) : bits_(d.marker_size * d.marker_size) {
    for (int id = 0; id < d.marker_count; ++id) {
      const auto rot = rotations(d.codes[id], d.marker_size);
      rotated_.insert(rotated_.end(), rot.begin(), rot.end());
    }
  }

  std::optional<CodeMatch> match(std::uint64_t observed, int capacity) const {
    observed &= bits_ >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits_) - 1;
    std::optional<CodeMatch> best;
    for (std::size_t e = 0; e < rotated_.size(); ++e) {
      const int dist = std::popcount(observed ^ rotated_[e]);
      if (dist <= capacity && (!best || dist < best->distance)) {
        best = CodeMatch{static_cast<int>(e / 4), static_cast<int>(e % 4), dist};
      }
    }
    return best;
  }

 private:
  int bits_;
  std::vector<std::uint64_t> rotated_;
};

/// `code` with `count` distinct bits among the low `bits` flipped, chosen by `rng`.
inline std::uint64_t flipRandomBits(std::uint64_t code, int bits, int count, std::mt19937_64& rng) {
  std::uint64_t flipped = 0;
  for (int done = 0; done < count;) {
    const std::uint64_t bit = std::uint64_t{1} << (rng() % static_cast<std::uint64_t>(bits));
    if (flipped & bit) continue;
    flipped |= bit;
    ++done;
  }
  return code ^ flipped;
}

}  // namespace fidpose::test
