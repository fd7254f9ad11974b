// SPDX-License-Identifier: Apache-2.0
#include "text/utf8.hpp"

#include <cstdint>

namespace fidpose {
namespace {

/// Decodes the character at `text[*at]` and moves `*at` past it; false when the bytes there are not one
/// well-formed UTF-8 character.
bool nextCodePoint(std::string_view text, std::size_t* at, std::uint32_t* code) {
  const auto lead = static_cast<unsigned char>(text[*at]);
  if (lead < 0x80) {
    *code = lead;
    ++*at;
    return true;
  }
  const std::size_t length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 0;
  if (length == 0 || lead > 0xF4 || *at + length > text.size()) return false;
  std::uint32_t c = lead & (0x7Fu >> length);
  for (std::size_t k = 1; k < length; ++k) {
    const auto next = static_cast<unsigned char>(text[*at + k]);
    if ((next & 0xC0) != 0x80) return false;
    c = (c << 6) | (next & 0x3Fu);
  }
  constexpr std::uint32_t kSmallest[5] = {0, 0, 0x80, 0x800, 0x10000};  // shorter forms are overlong
  if (c < kSmallest[length] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return false;
  *code = c;
  *at += length;
  return true;
}

}  // namespace

bool validUtf8(std::string_view text) {
  std::uint32_t code = 0;
  for (std::size_t i = 0; i < text.size();) {
    if (!nextCodePoint(text, &i, &code)) return false;
  }
  return true;
}

bool printableUtf8(std::string_view text) {
  std::uint32_t code = 0;
  for (std::size_t i = 0; i < text.size();) {
    if (!nextCodePoint(text, &i, &code)) return false;
    if (code < 0x20 || (code >= 0x7F && code <= 0x9F)) return false;
    if (code == 0x2028 || code == 0x2029 || code == 0xFFFE || code == 0xFFFF) return false;
  }
  return true;
}

}  // namespace fidpose
