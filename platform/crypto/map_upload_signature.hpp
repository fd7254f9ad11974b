// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <span>

#include "core/status.hpp"
#include "fidpose/map_ack_t.hpp"
#include "platform/crypto/key_file.hpp"

namespace fidpose::platform {

/// Signs an encoded map_upload_t in place: writes HMAC-SHA256(key, kMapUploadLabel || signed bytes) into
/// its last 32 bytes (map_upload_t.lcm, platform/lcm/map_messages.hpp). kInvalidArgument when `encoded` is
/// too short to hold a fingerprint and a signature or the key is empty, kUnavailable when libcrypto fails.
Status signMapUpload(const HmacKey& key, std::span<std::uint8_t> encoded);

/// True when the last 32 bytes of the encoded map_upload_t `encoded` are the HMAC-SHA256 under `key` of
/// kMapUploadLabel and the bytes before them (compared in constant time). Works on the received bytes,
/// before decoding. False for bytes too short to hold a signature, an empty key, or a libcrypto failure.
/// Checks the signature only: which key a key_id names and whether node_id is the node's are the
/// caller's (authenticateMapUpload in map_keys.hpp does both).
bool verifyMapUpload(const HmacKey& key, std::span<const std::uint8_t> encoded);

/// Signs `ack` with `key` known by `key_id` (> 0): sets ack->key_id and writes HMAC-SHA256(key,
/// kMapAckLabel || its encoding without the signature) into ack->signature (map_ack_t.lcm). Allocates
/// nothing. kInvalidArgument for an empty key, a key_id <= 0 or an ack that does not encode (its
/// signature is then zeroed), kUnavailable when libcrypto fails.
Status signMapAck(const HmacKey& key, std::int32_t key_id, map_ack_t* ack);

/// True when the encoded map_ack_t `encoded` ends with the HMAC-SHA256 under `key` of kMapAckLabel and
/// the bytes before the signature. As verifyMapUpload otherwise; the ack's fields are the caller's to
/// match against its upload.
bool verifyMapAck(const HmacKey& key, std::span<const std::uint8_t> encoded);

}  // namespace fidpose::platform
