#pragma once

#include <cstdint>
#include <span>

#include "core/status.hpp"
#include "platform/crypto/key_file.hpp"

namespace fidpose::platform {

/// Signs an encoded map_upload_t in place: writes HMAC-SHA256(key, signed bytes) into its last 32 bytes
/// (map_upload_t.lcm, platform/lcm/map_messages.hpp). kInvalidArgument when `encoded` is too short to hold
/// a fingerprint and a signature or the key is empty, kUnavailable when libcrypto fails.
Status signMapUpload(const HmacKey& key, std::span<std::uint8_t> encoded);

/// True when the last 32 bytes of the encoded map_upload_t `encoded` are the HMAC-SHA256 under `key` of
/// the bytes before them (compared in constant time). Works on the received bytes, before decoding. False
/// for bytes too short to hold a signature, an empty key, or a libcrypto failure.
bool verifyMapUpload(const HmacKey& key, std::span<const std::uint8_t> encoded);

}  // namespace fidpose::platform
