// SPDX-License-Identifier: Apache-2.0
#include "platform/lcm/map_messages.hpp"

#include <algorithm>
#include <cstring>

#include "platform/lcm/message_rules.hpp"

namespace fidpose::platform {
namespace {
constexpr std::size_t kFingerprintBytes = 8;
// Offsets of the fixed fields of an encoded map_upload_t (map_upload_t.lcm, big-endian, in field order
// after the 8-byte fingerprint): utime, sender_seq, key_id, node_id, version, num_markers.
constexpr std::size_t kSenderSeqOffset = 16;
constexpr std::size_t kKeyIdOffset = 24;
constexpr std::size_t kNodeIdOffset = 28;
constexpr std::size_t kVersionOffset = 32;
constexpr std::size_t kNumMarkersOffset = 36;
}  // namespace

bool readMapUploadHeader(std::span<const std::uint8_t> encoded, MapUploadHeader* header) {
  if (encoded.size() < mapUploadEncodedSize(0) || lcmWireInt64(encoded.data()) != map_upload_t::getHash()) {
    return false;
  }
  const std::uint8_t* p = encoded.data();
  header->sender_seq = lcmWireInt64(p + kSenderSeqOffset);
  header->key_id = lcmWireInt32(p + kKeyIdOffset);
  header->node_id = lcmWireInt32(p + kNodeIdOffset);
  header->version = lcmWireInt32(p + kVersionOffset);
  header->num_markers = lcmWireInt32(p + kNumMarkersOffset);
  return true;
}

std::span<const std::uint8_t> mapAckSignedBytes(std::span<const std::uint8_t> encoded) {
  if (encoded.size() < kFingerprintBytes + kMapSignatureBytes) return {};
  return encoded.first(encoded.size() - kMapSignatureBytes);
}

std::span<const std::uint8_t> mapUploadSignedBytes(std::span<const std::uint8_t> encoded) {
  if (encoded.size() < kFingerprintBytes + kMapSignatureBytes) return {};
  return encoded.first(encoded.size() - kMapSignatureBytes);
}

std::span<const std::uint8_t> mapUploadSignature(std::span<const std::uint8_t> encoded) {
  if (encoded.size() < kFingerprintBytes + kMapSignatureBytes) return {};
  return encoded.last(kMapSignatureBytes);
}

void setMapAckReasonText(std::string_view text, map_ack_t* ack) {
  constexpr std::size_t kCapacity = sizeof(ack->reason_text);
  const std::size_t n = std::min(text.size(), kCapacity - 1);
  std::memset(ack->reason_text, 0, kCapacity);
  std::memcpy(ack->reason_text, text.data(), n);
}

std::string_view mapAckReasonText(const map_ack_t& ack) {
  constexpr std::size_t kCapacity = sizeof(ack.reason_text);
  const auto* text = reinterpret_cast<const char*>(ack.reason_text);
  const void* nul = std::memchr(text, 0, kCapacity);
  const std::size_t n = nul ? static_cast<std::size_t>(static_cast<const char*>(nul) - text) : kCapacity;
  return {text, n};
}

}  // namespace fidpose::platform
