// SPDX-License-Identifier: Apache-2.0
#pragma once

// Arithmetic on int64 time stamps that come from outside (a driver, a message): no signed overflow, whatever
// the values. Saturating results stay ordered (a difference that does not fit is INT64_MAX or INT64_MIN).

#include <cstdint>
#include <limits>

namespace fidpose {

/// a - b, saturated to the int64 range.
constexpr std::int64_t saturatingSub(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (!__builtin_sub_overflow(a, b, &r)) return r;
  return b < 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
}

/// a + b, saturated to the int64 range.
constexpr std::int64_t saturatingAdd(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (!__builtin_add_overflow(a, b, &r)) return r;
  return b > 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
}

/// a * b, saturated to the int64 range.
constexpr std::int64_t saturatingMul(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (!__builtin_mul_overflow(a, b, &r)) return r;
  return (a < 0) != (b < 0) ? std::numeric_limits<std::int64_t>::min()
                            : std::numeric_limits<std::int64_t>::max();
}

/// Seconds from `earlier_us` to `later_us` (microsecond stamps): exact while the difference fits in int64,
/// and a finite double for any two values otherwise.
constexpr double secondsBetweenUs(std::int64_t later_us, std::int64_t earlier_us) {
  std::int64_t d = 0;
  if (!__builtin_sub_overflow(later_us, earlier_us, &d)) return 1e-6 * static_cast<double>(d);
  return 1e-6 * (static_cast<double>(later_us) - static_cast<double>(earlier_us));
}

}  // namespace fidpose
