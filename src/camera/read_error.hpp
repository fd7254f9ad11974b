// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "core/status.hpp"

namespace fidpose {

/// The outcome of reading a text input (a calibration file, ...): success, or a status code with the
/// 1-based line of the problem and a message naming the field, e.g.
/// "line 7: camera_matrix.data: 8 numbers, but rows x cols = 3 x 3 = 9". Fixed-size; no allocation.
struct ReadError {
  static constexpr int kMessageCapacity = 256;  ///< bytes of `message`, terminating zero included

  StatusCode code = StatusCode::kOk;    ///< kOk on success
  int line = 0;                         ///< 1-based line of the problem; 0 when it concerns the whole input
  char message[kMessageCapacity] = {};  ///< zero-terminated; starts with "line N: " when `line` > 0

  /// True on success.
  [[nodiscard]] bool ok() const { return code == StatusCode::kOk; }

  /// A success.
  static ReadError success() { return {}; }

  /// A failure at `line` (0 = none) with a printf-style message (truncated to fit).
  static ReadError failure(StatusCode code, int line, const char* format, ...)
#if defined(__GNUC__)
      __attribute__((format(printf, 3, 4)))
#endif
      ;
};

}  // namespace fidpose
