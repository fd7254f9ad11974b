// SPDX-License-Identifier: Apache-2.0
#include "dict/dictionary.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <limits>
#include <utility>
#include <vector>

#include "dict/predefined_codes.hpp"

namespace fidpose {
namespace {

constexpr int kMaxMarkerSize = 8;                          // n*n bits must fit a 64-bit code
constexpr int kMaxKeyBits = 16;                            // largest bucket key of the multi-index search
constexpr std::uint64_t kHashMul = 0x9E3779B97F4A7C15ULL;  // Fibonacci hashing

std::uint64_t codeMask(int n) {
  const int bits = n * n;
  return bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
}

// Without a hardware popcount the compiler calls a library routine; the inline bit-parallel count is
// faster there and lets the scans be vectorised.
inline int popcount64(std::uint64_t x) {
#if defined(__POPCNT__) || defined(__aarch64__) || defined(__ARM_NEON)
  return std::popcount(x);
#else
  x = x - ((x >> 1) & 0x5555555555555555ULL);
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
#endif
}

bool validMarkerSize(int n) { return n >= 1 && n <= kMaxMarkerSize; }

// The cached minimum distance when `dict` is (a copy of) a predefined dictionary, else -1.
int cachedMinimumDistance(const Dictionary& dict) {
  for (int i = 0; i < kDictionaryCount; ++i) {
    const Dictionary& p = detail::kPredefinedDictionaries[i];
    if (dict.codes == p.codes && dict.marker_count == p.marker_count && dict.marker_size == p.marker_size) {
      return detail::kPredefinedMinimumDistance[i];
    }
  }
  return -1;
}

}  // namespace

const Dictionary& dictionary(DictionaryId id) {
  const auto i = static_cast<int>(id);
  assert(i >= 0 && i < kDictionaryCount);
  return detail::kPredefinedDictionaries[i];
}

const Dictionary* findDictionary(std::string_view name) {
  for (const Dictionary& d : detail::kPredefinedDictionaries) {
    if (name == d.name) return &d;
  }
  return nullptr;
}

std::uint64_t rotateCode90(std::uint64_t code, int n) {
  assert(validMarkerSize(n));
  const int bits = n * n;
  std::uint64_t out = 0;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      // numpy rot90(a, 1): out[r][c] = a[c][n-1-r]; cell (r, c) is bit bits-1-(r*n+c).
      const int src = bits - 1 - (c * n + (n - 1 - r));
      if ((code >> src) & 1U) out |= std::uint64_t{1} << (bits - 1 - (r * n + c));
    }
  }
  return out;
}

void markerCells(const Dictionary& d, int id, std::uint8_t* cells) {
  assert(validMarkerSize(d.marker_size));
  const int n = d.marker_size;
  const int side = n + 2;
  std::fill(cells, cells + side * side, std::uint8_t{0});
  if (id < 0 || id >= d.marker_count) return;
  const std::uint64_t code = d.codes[id];
  const int bits = n * n;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      cells[(r + 1) * side + (c + 1)] = static_cast<std::uint8_t>((code >> (bits - 1 - (r * n + c))) & 1U);
    }
  }
}

std::uint64_t codeFromCells(const std::uint8_t* cells, int n) {
  assert(validMarkerSize(n));
  const int side = n + 2;
  std::uint64_t code = 0;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      code = (code << 1) | (cells[(r + 1) * side + (c + 1)] != 0 ? 1U : 0U);
    }
  }
  return code;
}

int minimumHammingDistance(const Dictionary& dict) {
  const int n = dict.marker_size;
  int best = n * n + 1;
  if (dict.marker_count <= 0 || !validMarkerSize(n)) return best;
  const auto count = static_cast<std::size_t>(dict.marker_count);
  std::vector<std::uint64_t> rot(4 * count);
  for (std::size_t i = 0; i < count; ++i) {
    rot[4 * i] = dict.codes[i] & codeMask(n);
    for (std::size_t k = 1; k < 4; ++k) rot[4 * i + k] = rotateCode90(rot[4 * i + k - 1], n);
    // |rot_a - rot_b| = |rot_0 - rot_(b-a)|: comparing rotation 0 with the others covers every pair.
    for (std::size_t k = 1; k < 4; ++k) best = std::min(best, popcount64(rot[4 * i] ^ rot[4 * i + k]));
  }
  for (std::size_t i = 0; i < count && best > 0; ++i) {
    const std::uint64_t a = rot[4 * i];
    for (std::size_t j = 4 * (i + 1); j < 4 * count; ++j) best = std::min(best, popcount64(a ^ rot[j]));
  }
  return best;
}

Status DictionaryMatcher::init(const Dictionary& dict, int max_correction) {
  const int n = dict.marker_size;
  if (!validMarkerSize(n)) {
    return Status::failure(StatusCode::kInvalidArgument, "dictionary marker_size not in 1..8");
  }
  if (dict.marker_count <= 0 || dict.codes == nullptr) {
    return Status::failure(StatusCode::kInvalidArgument, "dictionary has no codes");
  }
  // Indices into the rotated codes are 32-bit.
  if (dict.marker_count > std::numeric_limits<std::int32_t>::max() / 4) {
    return Status::failure(StatusCode::kInvalidArgument, "dictionary has too many codes");
  }
  if (dict.max_correction_bits < 0) {
    return Status::failure(StatusCode::kInvalidArgument, "dictionary max_correction_bits is negative");
  }
  const std::uint64_t mask = codeMask(n);
  for (int i = 0; i < dict.marker_count; ++i) {
    if (dict.codes[i] & ~mask) {
      return Status::failure(StatusCode::kInvalidArgument, "dictionary code has bits beyond marker_size^2");
    }
  }

  int min_distance = cachedMinimumDistance(dict);
  if (min_distance < 0) min_distance = minimumHammingDistance(dict);
  const int safe = min_distance >= 1 ? (min_distance - 1) / 2 : 0;
  int capacity = dict.max_correction_bits;
  if (max_correction >= 0) {
    capacity =
        max_correction <= capacity ? max_correction : std::min(max_correction, std::max(capacity, safe));
  }

  const auto total = static_cast<std::uint32_t>(4 * dict.marker_count);
  FixedVector<std::uint64_t> rotated(total);
  for (int i = 0; i < dict.marker_count; ++i) {
    std::uint64_t c = dict.codes[i];
    for (int k = 0; k < 4; ++k, c = rotateCode90(c, n)) rotated.push(c);
  }

  // Exact table at most half full; duplicates keep the lowest index (the tie rule of match()).
  const int table_bits = std::max(4, static_cast<int>(std::bit_width(std::uint64_t{total} * 2 - 1)));
  FixedVector<std::uint32_t> exact(std::size_t{1} << table_bits);
  exact.resizeUninitialized(exact.capacity());
  std::fill(exact.begin(), exact.end(), 0U);
  const int exact_shift = 64 - table_bits;
  const std::size_t slot_mask = exact.size() - 1;
  for (std::uint32_t e = 0; e < total; ++e) {
    std::size_t s = static_cast<std::size_t>((rotated[e] * kHashMul) >> exact_shift);
    while (exact[s] != 0 && rotated[exact[s] - 1] != rotated[e]) s = (s + 1) & slot_mask;
    if (exact[s] == 0) exact[s] = e + 1;
  }

  // Multi-index buckets, when the capacity splits the bits into at most kMaxChunks chunks of >= 1 bit.
  const int bits = n * n;
  const int chunk_count = (capacity > 0 && capacity + 1 <= std::min(kMaxChunks, bits)) ? capacity + 1 : 0;
  std::array<Chunk, kMaxChunks> chunks{};
  std::size_t bucket_total = 0;
  const int key_cap = std::min(kMaxKeyBits, static_cast<int>(std::bit_width(std::uint64_t{total})));
  for (int j = 0, start = 0; j < chunk_count; ++j) {
    const int width = bits / chunk_count + (j < bits % chunk_count ? 1 : 0);
    chunks[j].shift = static_cast<std::uint8_t>(start);
    chunks[j].key_bits = static_cast<std::uint8_t>(std::min(width, key_cap));
    chunks[j].first_bucket = static_cast<std::uint32_t>(bucket_total);
    bucket_total += (std::size_t{1} << chunks[j].key_bits) + 1;
    start += width;
  }
  FixedVector<std::uint32_t> bucket_start(bucket_total);
  bucket_start.resizeUninitialized(bucket_total);
  std::fill(bucket_start.begin(), bucket_start.end(), 0U);
  FixedVector<std::uint32_t> bucket_entries(std::size_t{total} * static_cast<std::size_t>(chunk_count));
  bucket_entries.resizeUninitialized(bucket_entries.capacity());
  for (int j = 0; j < chunk_count; ++j) {
    const Chunk& ch = chunks[j];
    std::uint32_t* starts = bucket_start.data() + ch.first_bucket;
    std::uint32_t* entries = bucket_entries.data() + std::size_t{total} * static_cast<std::size_t>(j);
    const std::uint64_t key_mask = (std::uint64_t{1} << ch.key_bits) - 1;
    const std::size_t buckets = std::size_t{1} << ch.key_bits;
    // Counting sort by key; scanning e upwards keeps each bucket's indices ascending.
    for (std::uint32_t e = 0; e < total; ++e) ++starts[((rotated[e] >> ch.shift) & key_mask) + 1];
    for (std::size_t b = 0; b < buckets; ++b) starts[b + 1] += starts[b];
    std::vector<std::uint32_t> next(starts, starts + buckets);
    for (std::uint32_t e = 0; e < total; ++e) entries[next[(rotated[e] >> ch.shift) & key_mask]++] = e;
  }

  dict_ = &dict;
  max_correction_ = capacity;
  min_distance_ = min_distance;
  unique_ = 2 * capacity < min_distance;
  code_mask_ = mask;
  rotated_ = std::move(rotated);
  exact_ = std::move(exact);
  exact_shift_ = exact_shift;
  chunks_ = chunks;
  chunk_count_ = chunk_count;
  bucket_start_ = std::move(bucket_start);
  bucket_entries_ = std::move(bucket_entries);
  return Status::success();
}

std::int64_t DictionaryMatcher::exactLookup(std::uint64_t code) const {
  const std::size_t slot_mask = exact_.size() - 1;
  std::size_t s = static_cast<std::size_t>((code * kHashMul) >> exact_shift_);
  while (exact_[s] != 0) {
    if (rotated_[exact_[s] - 1] == code) return exact_[s] - 1;
    s = (s + 1) & slot_mask;
  }
  return -1;
}

std::optional<CodeMatch> DictionaryMatcher::match(std::uint64_t observed) const {
  if (dict_ == nullptr) return std::nullopt;
  observed &= code_mask_;
  const auto toMatch = [](std::uint32_t index, int distance) {
    return CodeMatch{static_cast<int>(index / 4), static_cast<int>(index % 4), distance};
  };
  // Distance 0 is the common case for a real marker and the best possible answer.
  if (const std::int64_t hit = exactLookup(observed); hit >= 0) {
    return toMatch(static_cast<std::uint32_t>(hit), 0);
  }
  if (max_correction_ == 0) return std::nullopt;

  int best_distance = max_correction_ + 1;
  std::uint32_t best_index = std::numeric_limits<std::uint32_t>::max();
  const auto consider = [&](std::uint32_t e) {
    const int d = popcount64(observed ^ rotated_[e]);
    if (d < best_distance || (d == best_distance && e < best_index)) {
      best_distance = d;
      best_index = e;
    }
  };
  const auto total = static_cast<std::uint32_t>(rotated_.size());
  if (chunk_count_ == 0) {
    for (std::uint32_t e = 0; e < total; ++e) {
      consider(e);
      if (unique_ && best_distance <= max_correction_) break;
    }
  } else {
    for (int j = 0; j < chunk_count_; ++j) {
      const Chunk& ch = chunks_[j];
      const std::uint64_t key = (observed >> ch.shift) & ((std::uint64_t{1} << ch.key_bits) - 1);
      const std::uint32_t* starts = bucket_start_.data() + ch.first_bucket;
      const std::uint32_t* entries =
          bucket_entries_.data() + std::size_t{total} * static_cast<std::size_t>(j);
      for (std::uint32_t p = starts[key]; p < starts[key + 1]; ++p) consider(entries[p]);
      // With a unique answer any hit is it; otherwise every chunk must be searched for the nearest.
      if (unique_ && best_distance <= max_correction_) break;
    }
  }
  if (best_distance > max_correction_) return std::nullopt;
  return toMatch(best_index, best_distance);
}

}  // namespace fidpose
