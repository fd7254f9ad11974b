#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "fidpose/map_ack_t.hpp"
#include "fidpose/map_upload_t.hpp"

namespace fidpose::platform {

/// Length of map_upload_t.signature (HMAC-SHA256), bytes.
inline constexpr std::size_t kMapSignatureBytes = 32;

/// The bytes of an encoded map_upload_t that its signature covers (map_upload_t.lcm): all but the last
/// kMapSignatureBytes, fingerprint included. Empty when `encoded` is too short to hold a fingerprint and
/// a signature. Works on the received bytes, so a node verifies before decoding.
std::span<const std::uint8_t> mapUploadSignedBytes(std::span<const std::uint8_t> encoded);

/// The signature bytes of an encoded map_upload_t: its last kMapSignatureBytes. Empty when too short.
std::span<const std::uint8_t> mapUploadSignature(std::span<const std::uint8_t> encoded);

/// Writes `text` into ack->reason_text, cut to 63 bytes and NUL-padded. Allocates nothing.
void setMapAckReasonText(std::string_view text, map_ack_t* ack);

/// The text of ack->reason_text, up to its first NUL (all 64 bytes when it has none).
std::string_view mapAckReasonText(const map_ack_t& ack);

}  // namespace fidpose::platform
