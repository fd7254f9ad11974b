// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>

namespace fidpose::node {

/// A fixed histogram of durations in microseconds for percentiles without storing samples: 10 us bins up
/// to 10 ms, 1 ms bins up to 1 s, one bin above. Plain data; add() and percentile() never allocate.
class LatencyHistogram {
 public:
  static constexpr int kFineBins = 1000;                     ///< 10 us each: [0, 10 ms)
  static constexpr int kCoarseBins = 990;                    ///< 1 ms each: [10 ms, 1 s)
  static constexpr int kBins = kFineBins + kCoarseBins + 1;  ///< the last holds everything >= 1 s

  /// Counts one duration (negative ones count as 0).
  void add(std::int64_t us) {
    ++bins_[static_cast<std::size_t>(binOf(us))];
    ++count_;
    if (us > max_us_) max_us_ = us;
  }
  /// Forgets every sample.
  void clear() {
    bins_.fill(0);
    count_ = 0;
    max_us_ = 0;
  }
  [[nodiscard]] std::uint64_t count() const { return count_; }
  /// Largest duration added, microseconds (0 when empty).
  [[nodiscard]] std::int64_t maxUs() const { return max_us_; }
  /// The duration below which a fraction `q` (0..1) of the samples lie, microseconds: the upper edge of
  /// the bin holding that rank (so within one bin width above the true value); -1 when empty.
  [[nodiscard]] std::int64_t percentileUs(double q) const {
    if (count_ == 0) return -1;
    const double rank = q * static_cast<double>(count_);
    std::uint64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += bins_[static_cast<std::size_t>(b)];
      if (static_cast<double>(seen) >= rank && seen > 0) return upperEdgeUs(b);
    }
    return max_us_;
  }
  /// Adds another histogram's samples.
  void merge(const LatencyHistogram& other) {
    for (int b = 0; b < kBins; ++b)
      bins_[static_cast<std::size_t>(b)] += other.bins_[static_cast<std::size_t>(b)];
    count_ += other.count_;
    if (other.max_us_ > max_us_) max_us_ = other.max_us_;
  }

 private:
  static int binOf(std::int64_t us) {
    if (us < 0) us = 0;
    if (us < 10'000) return static_cast<int>(us / 10);
    if (us < 1'000'000) return kFineBins + static_cast<int>((us - 10'000) / 1000);
    return kBins - 1;
  }
  std::int64_t upperEdgeUs(int bin) const {
    if (bin < kFineBins) return 10 * (bin + 1);
    if (bin < kBins - 1) return 10'000 + 1000 * static_cast<std::int64_t>(bin - kFineBins + 1);
    return max_us_;
  }

  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_us_ = 0;
};

}  // namespace fidpose::node
