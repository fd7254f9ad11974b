// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace fidpose::platform {

/// Length of a SHA-256 digest and of an HMAC-SHA256 tag, bytes.
inline constexpr std::size_t kSha256Bytes = 32;

/// A SHA-256 digest or an HMAC-SHA256 tag.
using Digest256 = std::array<std::uint8_t, kSha256Bytes>;

/// HMAC-SHA256 (RFC 2104 with SHA-256, as in RFC 4231) of `message` under `key` (any length; keys longer
/// than 64 bytes are hashed first, as the RFC says). Computed by OpenSSL's libcrypto. Off the frame path
/// (libcrypto may allocate). Returns false only when libcrypto fails, with `tag` zeroed.
bool hmacSha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> message, Digest256* tag);

/// HMAC-SHA256 under `key` of the concatenation of `parts` (a label and a message, without copying them
/// into one buffer). As hmacSha256 otherwise.
bool hmacSha256Parts(std::span<const std::uint8_t> key, std::span<const std::span<const std::uint8_t>> parts,
                     Digest256* tag);

/// SHA-256 (FIPS 180-4) of `message`, by libcrypto. False only when libcrypto fails, with `digest` zeroed.
bool sha256(std::span<const std::uint8_t> message, Digest256* digest);

/// True when `a` and `b` have the same length and the same bytes. For equal lengths the time taken does
/// not depend on where they differ (CRYPTO_memcmp), so comparing a received tag leaks nothing about it.
bool constantTimeEqual(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b);

/// Overwrites `bytes` with zeros in a way the compiler does not remove (OPENSSL_cleanse), for secrets.
void wipeSecret(std::span<std::uint8_t> bytes);

}  // namespace fidpose::platform
