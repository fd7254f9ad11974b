// SPDX-License-Identifier: Apache-2.0
#include "core/parse_error.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace fidpose {

std::string ParseError::toString() const { return ok() ? std::string("ok") : std::string(message); }

ParseError ParseError::failure(StatusCode code, int line, int column, std::string_view path,
                               const char* format, ...) {
  ParseError e;
  e.code = code == StatusCode::kOk ? StatusCode::kParseError : code;
  e.line = std::max(line, 0);
  e.column = e.line > 0 ? std::max(column, 0) : 0;
  const std::size_t path_bytes = std::min(path.size(), static_cast<std::size_t>(kPathCapacity - 1));
  if (path_bytes > 0) std::memcpy(e.path, path.data(), path_bytes);  // an empty view may hold null
  e.path[path_bytes] = '\0';

  int used = 0;
  auto room = [&] { return static_cast<std::size_t>(kMessageCapacity - used); };
  auto advance = [&](int n) { used = std::min(kMessageCapacity - 1, used + std::max(n, 0)); };
  if (path_bytes > 0) advance(std::snprintf(e.message, room(), "%s: ", e.path));
  va_list args;
  va_start(args, format);
  advance(std::vsnprintf(e.message + used, room(), format, args));
  va_end(args);
  if (e.line > 0 && e.column > 0) {
    advance(std::snprintf(e.message + used, room(), " (line %d, column %d)", e.line, e.column));
  } else if (e.line > 0) {
    advance(std::snprintf(e.message + used, room(), " (line %d)", e.line));
  }
  if (e.message[0] == '\0') std::snprintf(e.message, kMessageCapacity, "%s", statusMessage(e.code));
  return e;
}

}  // namespace fidpose
