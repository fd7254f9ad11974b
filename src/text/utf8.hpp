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

/// True when `text` is well-formed UTF-8: no stray continuation byte, no overlong form, no surrogate
/// (U+D800..U+DFFF), nothing above U+10FFFF. Allocation-free.
bool validUtf8(std::string_view text);

/// True when `text` is well-formed UTF-8 without control characters (C0, DEL, C1), line or paragraph
/// separators (U+2028, U+2029) or the non-characters U+FFFE and U+FFFF: text a YAML file holds and reads
/// back unchanged (a map's name, a file name a tool writes). Allocation-free.
bool printableUtf8(std::string_view text);

}  // namespace fidpose
