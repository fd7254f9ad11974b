// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/fixed_vector.hpp"
#include "core/status.hpp"

namespace fidpose {

/// OpenCV's predefined dictionaries, with OpenCV's enum values and names.
enum class DictionaryId : std::int8_t {
  DICT_4X4_50 = 0,
  DICT_4X4_100,
  DICT_4X4_250,
  DICT_4X4_1000,
  DICT_5X5_50,
  DICT_5X5_100,
  DICT_5X5_250,
  DICT_5X5_1000,
  DICT_6X6_50,
  DICT_6X6_100,
  DICT_6X6_250,
  DICT_6X6_1000,
  DICT_7X7_50,
  DICT_7X7_100,
  DICT_7X7_250,
  DICT_7X7_1000,
  DICT_ARUCO_ORIGINAL,
  DICT_APRILTAG_16h5,
  DICT_APRILTAG_25h9,
  DICT_APRILTAG_36h10,
  DICT_APRILTAG_36h11,
  DICT_ARUCO_MIP_36h12,
};
inline constexpr int kDictionaryCount = 22;

/// One dictionary's codes, byte-compatible with OpenCV's.
/// A code holds the marker's interior (border excluded), markerSize x markerSize cells, row-major from the
/// printed top-left cell; the first cell is the most significant of the markerSize^2 used bits; 1 = white.
struct Dictionary {
  DictionaryId id;
  const char* name;            ///< as OpenCV spells it, e.g. "DICT_6X6_250"
  int marker_size;             ///< cells per side of the interior (4..7)
  int marker_count;            ///< number of ids (0 .. marker_count-1)
  int max_correction_bits;     ///< OpenCV 5.1's correction capacity: bit errors corrected by default
  const std::uint64_t* codes;  ///< marker_count codes
};

/// The dictionary with that id (always exists).
const Dictionary& dictionary(DictionaryId id);
/// The dictionary whose OpenCV name is `name`, or null.
const Dictionary* findDictionary(std::string_view name);

/// Rotates an n x n code by 90 degrees counter-clockwise (numpy's rot90(bits, 1)): the cell at row r,
/// column c of the result is the cell at row c, column n-1-r of `code`. n is 1..8; bits above n*n are
/// ignored.
std::uint64_t rotateCode90(std::uint64_t code, int n);

/// Writes the printed grid of marker `id` into `cells`: (marker_size+2)^2 bytes, row-major from the printed
/// top-left cell, the one-cell black border included; 1 = white, 0 = black. An id outside
/// 0..marker_count-1 (a caller's bug) gives an all-black grid.
void markerCells(const Dictionary& d, int id, std::uint8_t* cells);

/// The code of the interior of a (n+2) x (n+2) grid laid out as markerCells() writes it (border ignored,
/// non-zero = white). n is 1..8.
std::uint64_t codeFromCells(const std::uint8_t* cells, int n);

/// A code read from an image, matched to a dictionary id.
struct CodeMatch {
  int id = -1;
  /// k such that the observed grid equals rot90(code(id), k) (counter-clockwise quarter turns, numpy).
  /// With the observed grid's corners numbered 0..3 from its top-left, clockwise, the printed corner j
  /// (0 = top-left, clockwise; DESIGN.md's order) is observed corner (j + 4 - k) % 4.
  int rotation = 0;
  int distance = 0;  ///< Hamming distance between observed grid and that rotation: the corrected bits
};

/// Matches observed codes against one dictionary with error correction. Built once (allocates at init);
/// `match` allocates nothing and never throws.
///
/// Example:
///   DictionaryMatcher m;
///   if (!m.init(dictionary(DictionaryId::DICT_6X6_250)).ok()) { ... }
///   if (auto hit = m.match(code)) { use(hit->id, hit->rotation, hit->distance); }
class DictionaryMatcher {
 public:
  /// `max_correction` < 0 takes the dictionary's default (max_correction_bits); a value up to the default
  /// is taken as given; values above the default are clamped to floor((min Hamming distance - 1) / 2) of
  /// the dictionary so that a match stays unique, but never below the default: the capacity is
  /// min(max_correction, max(default, floor((d_min - 1) / 2))). (Only DICT_ARUCO_ORIGINAL, d_min = 0, has a
  /// default above that bound; its default of 1 is kept, and matches within it need not be unique.)
  /// Fails with kInvalidArgument (and keeps the previous state) on a malformed dictionary.
  Status init(const Dictionary& dict, int max_correction = -1);

  /// The nearest id and rotation within the correction capacity, or nothing. Bits of `observed` above
  /// marker_size^2 are ignored. Nearest: smallest Hamming distance over all ids and rotations; ties go to
  /// the lowest id, then the lowest rotation. When 2 * capacity < d_min (every predefined dictionary but
  /// DICT_ARUCO_ORIGINAL) at most one (id, rotation) is within the capacity, so no tie can occur.
  [[nodiscard]] std::optional<CodeMatch> match(std::uint64_t observed) const;

  [[nodiscard]] const Dictionary* dict() const { return dict_; }
  [[nodiscard]] int maxCorrection() const { return max_correction_; }
  /// minimumHammingDistance() of the dictionary (cached for the predefined ones).
  [[nodiscard]] int minimumDistance() const { return min_distance_; }

  /// Most chunks of the multi-index search; larger capacities fall back to a linear scan.
  static constexpr int kMaxChunks = 16;

 private:
  /// A slice of the code's bits used as a bucket key: bits [shift, shift + key_bits).
  struct Chunk {
    std::uint8_t shift = 0;
    std::uint8_t key_bits = 0;
    std::uint32_t first_bucket = 0;  ///< index of this chunk's first bucket in bucket_start_
  };

  [[nodiscard]] std::int64_t exactLookup(std::uint64_t code) const;

  const Dictionary* dict_ = nullptr;
  int max_correction_ = 0;
  int min_distance_ = 0;
  bool unique_ = true;  ///< 2 * max_correction_ < min_distance_: the first hit within capacity is the answer
  std::uint64_t code_mask_ = 0;
  FixedVector<std::uint64_t> rotated_;  ///< 4 * marker_count codes: code(id) rotated k times at 4*id+k
  /// Exact-match table (open addressing, linear probing): 0 = empty, else index into rotated_ plus one.
  FixedVector<std::uint32_t> exact_;
  int exact_shift_ = 64;  ///< hash = (code * kHashMul) >> exact_shift_
  /// Multi-index search (pigeonhole): the bits are split into max_correction_ + 1 disjoint chunks; a code
  /// within max_correction_ of the observed one equals it on at least one chunk. Each chunk has buckets
  /// keyed by (part of) the chunk's value; a bucket lists the indices into rotated_, ascending.
  /// chunk_count_ = 0 with max_correction_ > 0 means a linear scan over rotated_.
  std::array<Chunk, kMaxChunks> chunks_{};
  int chunk_count_ = 0;
  FixedVector<std::uint32_t> bucket_start_;    ///< per chunk 2^key_bits + 1 offsets into that chunk's entries
  FixedVector<std::uint32_t> bucket_entries_;  ///< per chunk 4 * marker_count indices, chunk after chunk
};

/// Minimum Hamming distance between any two codes of `dict`, every rotation included (and between each
/// code and its own non-identity rotations): d_min = min over ids i and rotations k of
/// |rot90(code(i), k) xor code(j)| for every (j, k) != (i, 0). So a rotation-symmetric code gives 0.
/// marker_size^2 + 1 for an empty dictionary. Init-time/test helper; O(n^2), allocates.
int minimumHammingDistance(const Dictionary& dict);

}  // namespace fidpose
