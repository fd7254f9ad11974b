// SPDX-License-Identifier: Apache-2.0
#include "core/status.hpp"

namespace fidpose {

const char* statusMessage(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kInvalidArgument: return "invalid argument";
    case StatusCode::kCapacityExceeded: return "capacity exceeded";
    case StatusCode::kNotFound: return "not found";
    case StatusCode::kDegenerate: return "degenerate geometry";
    case StatusCode::kNotConverged: return "not converged";
    case StatusCode::kParseError: return "parse error";
    case StatusCode::kTimeout: return "timed out";
    case StatusCode::kIoError: return "i/o error";
    case StatusCode::kUnavailable: return "unavailable";
    case StatusCode::kRefused: return "refused";
  }
  return "unknown status";
}

}  // namespace fidpose
