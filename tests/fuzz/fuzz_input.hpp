// SPDX-License-Identifier: Apache-2.0
#pragma once

// Reads a libFuzzer input as a sequence of choices: small integers from its front, the rest as bytes.
// Once the input is used up every read gives zero, so any input is a complete run.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>

namespace fidpose::fuzz {

/// A cursor over one fuzzer input.
class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  /// The next byte (0 when none is left).
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }

  /// The next four bytes as an unsigned value, little-endian (missing bytes are 0).
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(byte()) << (8 * i);
    return v;
  }

  /// A value in lo..hi (inclusive) from the next byte.
  int range(int lo, int hi) { return lo + static_cast<int>(byte() % static_cast<unsigned>(hi - lo + 1)); }

  /// What is left of the input, consumed.
  std::span<const std::uint8_t> rest() {
    const std::span<const std::uint8_t> r(data_ + pos_, size_ - pos_);
    pos_ = size_;
    return r;
  }

  [[nodiscard]] std::size_t remaining() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// The input as text.
inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace fidpose::fuzz

/// A property the fuzz target checks: aborts (a finding, with the input saved by libFuzzer) when false.
#define FUZZ_CHECK(cond)                                                                 \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)
