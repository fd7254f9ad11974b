// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace fidpose {

/// Why an operation of the core failed. Each code has a static message (statusMessage); no allocation.
enum class StatusCode : std::uint8_t {
  kOk = 0,
  kInvalidArgument,   ///< a parameter or input is out of its documented range
  kCapacityExceeded,  ///< an input is larger than the limits the object was created with
  kNotFound,          ///< a looked-up name or id does not exist
  kDegenerate,        ///< geometry too degenerate for a solution (collinear points, zero area, ...)
  kNotConverged,      ///< an iterative method stopped at its iteration cap
  kParseError,        ///< a text or binary input is malformed
  kTimeout,           ///< nothing arrived within the wait allowed
  kIoError,           ///< a device or file operation failed (the detail names it)
  kUnavailable,       ///< a device or service is gone or not (yet) usable
  kRefused,           ///< a well-formed request that the rules refuse (signature, replay, limits)
};

/// A success or a failure with a reason. `detail` points to a string literal (static storage) or is null.
struct Status {
  StatusCode code = StatusCode::kOk;
  const char* detail = nullptr;

  [[nodiscard]] bool ok() const { return code == StatusCode::kOk; }
  static Status success() { return {}; }
  static Status failure(StatusCode c, const char* what) { return {c, what}; }
};

/// A short English name of a status code ("invalid argument", ...), static storage.
const char* statusMessage(StatusCode code);

}  // namespace fidpose
