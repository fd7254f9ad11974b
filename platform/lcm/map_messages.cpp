#include "platform/lcm/map_messages.hpp"

#include <algorithm>
#include <cstring>

namespace fidpose::platform {
namespace {
constexpr std::size_t kFingerprintBytes = 8;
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
