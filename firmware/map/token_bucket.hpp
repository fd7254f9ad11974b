// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cstdint>

namespace fidpose::node {

/// A token bucket: holds up to `capacity` tokens, gains `rate_per_s` a second, and take() spends one.
/// Bounds how many uploads a node answers per second (its ack rate and the HMAC work behind it).
/// Times are monotonic nanoseconds; a clock that steps back refills nothing. Allocates nothing.
class TokenBucket {
 public:
  /// Full bucket of `capacity` (>= 1) tokens, refilled at `rate_per_s` (> 0) from `now_ns` on.
  void init(double capacity, double rate_per_s, std::int64_t now_ns) {
    capacity_ = std::max(1.0, capacity);
    rate_per_ns_ = rate_per_s / 1e9;
    tokens_ = capacity_;
    last_ns_ = now_ns;
  }
  /// Spends one token when there is one (after refilling for the time since the last call): true then.
  bool take(std::int64_t now_ns) {
    if (now_ns > last_ns_) {
      tokens_ = std::min(capacity_, tokens_ + static_cast<double>(now_ns - last_ns_) * rate_per_ns_);
      last_ns_ = now_ns;
    }
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  double capacity_ = 1.0;
  double rate_per_ns_ = 0.0;
  double tokens_ = 0.0;
  std::int64_t last_ns_ = 0;
};

}  // namespace fidpose::node
