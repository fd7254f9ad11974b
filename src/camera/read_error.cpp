// SPDX-License-Identifier: Apache-2.0
#include "camera/read_error.hpp"

#include <cstdarg>
#include <cstdio>

namespace fidpose {

ReadError ReadError::failure(StatusCode code, int line, const char* format, ...) {
  ReadError e;
  e.code = code;
  e.line = line;
  int used = 0;
  if (line > 0) {
    used = std::snprintf(e.message, sizeof(e.message), "line %d: ", line);
    if (used < 0) used = 0;
  }
  if (used < kMessageCapacity) {
    va_list args;
    va_start(args, format);
    std::vsnprintf(e.message + used, sizeof(e.message) - static_cast<std::size_t>(used), format, args);
    va_end(args);
  }
  return e;
}

}  // namespace fidpose
