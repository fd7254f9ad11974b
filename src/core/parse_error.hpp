// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>

#include "core/status.hpp"

namespace fidpose {

/// Why and where reading a text input (a calibration, a marker map, a scene, a node config) failed: the one
/// error type of every reader of text files. Fixed size, filled without allocating.
///
/// `message` is the whole line for people: the key path, what is wrong and where, e.g.
/// "markers[2].side_m: must be a positive finite number, not '-0.05' (line 12, column 9)".
struct ParseError {
  static constexpr int kPathCapacity = 96;      ///< bytes of `path`, terminating zero included
  static constexpr int kMessageCapacity = 320;  ///< bytes of `message`, terminating zero included

  StatusCode code = StatusCode::kOk;    ///< kOk on success; kParseError, kNotFound, kCapacityExceeded, ...
  int line = 0;                         ///< 1-based line at fault; 0 when not tied to a place
  int column = 0;                       ///< 1-based column (characters) at fault; 0 when not known
  char path[kPathCapacity] = {};        ///< key path at fault ("markers[2].side_m"); empty when none
  char message[kMessageCapacity] = {};  ///< zero-terminated; empty on success

  /// True on success.
  [[nodiscard]] bool ok() const { return code == StatusCode::kOk; }
  /// The message ("ok" on success). Allocates: host tools and init time.
  [[nodiscard]] std::string toString() const;

  /// A success.
  static ParseError success() { return {}; }
  /// A failure at `line`:`column` (0 = unknown) for `path` (may be empty) with a printf-style text; the
  /// message is "path: text (line L, column C)" with the parts that are known (truncated to fit).
  static ParseError failure(StatusCode code, int line, int column, std::string_view path, const char* format,
                            ...)
#if defined(__GNUC__)
      __attribute__((format(printf, 5, 6)))
#endif
      ;
};

}  // namespace fidpose
