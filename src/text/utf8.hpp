// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string_view>

namespace fidpose {

/// The longest prefix of `text` of at most `max_bytes` bytes that does not cut a UTF-8 character: the cut
/// moves back over continuation bytes (10xxxxxx). For names shortened to fit a field that must stay valid
/// UTF-8 (a map's name and frame). Allocation-free.
inline std::string_view utf8Prefix(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  std::size_t n = max_bytes;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return text.substr(0, n);
}

}  // namespace fidpose
