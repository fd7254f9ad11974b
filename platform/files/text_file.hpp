// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>

namespace fidpose::platform {

/// Largest file readTextFile accepts by default, bytes.
inline constexpr std::size_t kMaxTextFileBytes = 16u << 20;

/// Reads the whole regular file `path` into `text`. False, with `text` unchanged and `error` set to one line
/// naming the path and the reason ("cannot open 'x.yml': No such file or directory"), when it cannot be
/// opened or read, is not a regular file, or is larger than `max_bytes`. Init-time use (allocates).
bool readTextFile(const std::string& path, std::string* text, std::string* error,
                  std::size_t max_bytes = kMaxTextFileBytes);

}  // namespace fidpose::platform
