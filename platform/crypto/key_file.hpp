// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/status.hpp"

namespace fidpose::platform {

/// Shortest pre-shared key accepted, bytes (the HMAC-SHA256 output length; RFC 2104 advises no less).
inline constexpr std::size_t kMinKeyBytes = 32;
/// Longest pre-shared key accepted, bytes.
inline constexpr std::size_t kMaxKeyBytes = 128;
/// Largest key file read, bytes.
inline constexpr std::size_t kMaxKeyFileBytes = 4096;

/// A pre-shared HMAC key held in a fixed buffer that is wiped when the key is replaced or destroyed.
class HmacKey {
 public:
  HmacKey() = default;
  HmacKey(const HmacKey&) = delete;
  HmacKey& operator=(const HmacKey&) = delete;
  ~HmacKey();

  /// Takes a copy of `bytes` (kMinKeyBytes..kMaxKeyBytes); kInvalidArgument (key unchanged) otherwise.
  Status set(std::span<const std::uint8_t> bytes);
  /// Wipes the key; empty() afterwards.
  void clear();

  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return {bytes_.data(), size_}; }
  [[nodiscard]] bool empty() const { return size_ == 0; }

 private:
  std::array<std::uint8_t, kMaxKeyBytes> bytes_{};
  std::size_t size_ = 0;
};

/// Reads a key from the text of a key file. The format (one secret shared by the host tools and the node):
///
///   # fidpose map upload key            <- lines whose first non-blank character is '#' are comments
///   3f9c0a...e1                         <- the key as hexadecimal digits, upper or lower case
///
/// Blanks and line ends between the digits are ignored, so the key may span lines. 64 to 256 digits
/// (kMinKeyBytes..kMaxKeyBytes bytes), an even number of them. Make one with `openssl rand -hex 32`.
/// kParseError for a character that is not a hex digit or an odd count, kInvalidArgument for a key
/// shorter than kMinKeyBytes or longer than kMaxKeyBytes; `key` is unchanged on failure.
Status parseKeyText(std::string_view text, HmacKey* key);

/// Reads the key file `path` (format of parseKeyText). The file must be a regular file owned by the
/// effective user and neither readable nor writable by group or others (mode 0600 or 0400), as OpenSSH
/// asks of a private key. On failure returns the status, leaves `key` unchanged and sets `error` to one
/// line naming the file and the problem ("key file 'k.hex': permissions 0644 are too open: ..."; "key file
/// 'k.hex': owned by uid 1000, not by this process's user (uid 0)"; "key file 'k.hex': key shorter than 32
/// bytes"). Init-time use (allocates).
Status loadKeyFile(const std::string& path, HmacKey* key, std::string* error);

/// The prefix of a key file spec that names a systemd credential instead of a path.
inline constexpr std::string_view kCredentialPrefix = "credential:";

/// Resolves a key file spec into a path: "credential:NAME" is $CREDENTIALS_DIRECTORY/NAME (the folder
/// systemd's LoadCredential= fills, readable by the service's user whatever the source file's owner);
/// anything else is a path and is returned as it is. kInvalidArgument with `error` naming the spec when
/// NAME is empty or holds a '/', or $CREDENTIALS_DIRECTORY is unset or empty.
Status resolveKeyFilePath(const std::string& spec, std::string* path, std::string* error);

}  // namespace fidpose::platform
