// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "fidpose/map_ack_t.hpp"
#include "fidpose/map_upload_t.hpp"

namespace fidpose::platform {

/// Length of map_upload_t.signature and map_ack_t.signature (HMAC-SHA256), bytes.
inline constexpr std::size_t kMapSignatureBytes = 32;

/// The protocol label signed before an encoded map_upload_t (map_upload_t.lcm): ASCII and one NUL.
inline constexpr std::string_view kMapUploadLabel{"fidpose map_upload v2\0", 22};
/// The protocol label signed before an encoded map_ack_t (map_ack_t.lcm): ASCII and one NUL.
inline constexpr std::string_view kMapAckLabel{"fidpose map_ack v2\0", 19};

/// The node id a node has out of the box (its map.node_id) and `fidpose map upload --node`'s default.
inline constexpr std::int32_t kDefaultMapNodeId = 1;

/// The fixed fields at the front of an encoded map_upload_t, read from the wire before decoding.
struct MapUploadHeader {
  std::int64_t sender_seq = 0;
  std::int32_t key_id = 0;
  std::int32_t node_id = 0;
  std::int32_t version = 0;
  std::int32_t num_markers = 0;
};

/// Fills `header` from the wire bytes of an encoded map_upload_t. False (header untouched) when the bytes
/// are shorter than an upload without markers or the fingerprint is not map_upload_t's. Reads only; the
/// counts are not checked here (MessageRules<map_upload_t>::checkWire does that).
bool readMapUploadHeader(std::span<const std::uint8_t> encoded, MapUploadHeader* header);

/// The bytes of an encoded map_upload_t that its signature covers (map_upload_t.lcm): all but the last
/// kMapSignatureBytes, fingerprint included. Empty when `encoded` is too short to hold a fingerprint and
/// a signature. Works on the received bytes, so a node verifies before decoding.
std::span<const std::uint8_t> mapUploadSignedBytes(std::span<const std::uint8_t> encoded);

/// The signature bytes of an encoded map_upload_t: its last kMapSignatureBytes. Empty when too short.
std::span<const std::uint8_t> mapUploadSignature(std::span<const std::uint8_t> encoded);

/// The bytes of an encoded map_ack_t that its signature covers (map_ack_t.lcm): all but the last
/// kMapSignatureBytes. Empty when too short.
std::span<const std::uint8_t> mapAckSignedBytes(std::span<const std::uint8_t> encoded);

/// Writes `text` into ack->reason_text, cut to 63 bytes and NUL-padded. Allocates nothing.
void setMapAckReasonText(std::string_view text, map_ack_t* ack);

/// The text of ack->reason_text, up to its first NUL (all 64 bytes when it has none).
std::string_view mapAckReasonText(const map_ack_t& ack);

}  // namespace fidpose::platform
