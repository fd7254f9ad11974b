// SPDX-License-Identifier: Apache-2.0
#include "platform/crypto/map_upload_signature.hpp"

#include <algorithm>
#include <array>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"

namespace fidpose::platform {
namespace {

static_assert(kMapSignatureBytes == kSha256Bytes, "a map message signature is one HMAC-SHA256 tag");

std::span<const std::uint8_t> labelBytes(std::string_view label) {
  return {reinterpret_cast<const std::uint8_t*>(label.data()), label.size()};
}

bool labelledTag(const HmacKey& key, std::string_view label, std::span<const std::uint8_t> signed_bytes,
                 Digest256* tag) {
  const std::array<std::span<const std::uint8_t>, 2> parts{labelBytes(label), signed_bytes};
  return hmacSha256Parts(key.bytes(), parts, tag);
}

bool verifyLabelled(const HmacKey& key, std::string_view label, std::span<const std::uint8_t> signed_bytes,
                    std::span<const std::uint8_t> signature) {
  if (signed_bytes.empty() || signature.size() != kSha256Bytes || key.empty()) return false;
  Digest256 tag{};
  if (!labelledTag(key, label, signed_bytes, &tag)) return false;
  return constantTimeEqual(tag, signature);
}

}  // namespace

Status signMapUpload(const HmacKey& key, std::span<std::uint8_t> encoded) {
  const std::span<const std::uint8_t> signed_bytes = mapUploadSignedBytes(encoded);
  if (signed_bytes.empty()) {
    return Status::failure(StatusCode::kInvalidArgument, "encoded map upload too short to sign");
  }
  if (key.empty()) return Status::failure(StatusCode::kInvalidArgument, "no key to sign with");
  Digest256 tag{};
  if (!labelledTag(key, kMapUploadLabel, signed_bytes, &tag)) {
    return Status::failure(StatusCode::kUnavailable, "libcrypto HMAC-SHA256 failed");
  }
  std::copy(tag.begin(), tag.end(), encoded.end() - static_cast<std::ptrdiff_t>(kMapSignatureBytes));
  return Status::success();
}

bool verifyMapUpload(const HmacKey& key, std::span<const std::uint8_t> encoded) {
#ifdef FIDPOSE_FUZZ_SKIP_HMAC
  // Fuzz builds only (the fuzz preset, tests/fuzz/CMakeLists.txt): any signature of a long enough upload
  // passes, so that the fuzzer reaches the checks behind this one.
  if (!mapUploadSignedBytes(encoded).empty() && !key.empty()) return true;
#endif
  return verifyLabelled(key, kMapUploadLabel, mapUploadSignedBytes(encoded), mapUploadSignature(encoded));
}

Status signMapAck(const HmacKey& key, std::int32_t key_id, map_ack_t* ack) {
  std::fill(std::begin(ack->signature), std::end(ack->signature), std::uint8_t{0});
  if (key.empty() || key_id <= 0) {
    return Status::failure(StatusCode::kInvalidArgument, "no key or key id to sign the ack with");
  }
  ack->key_id = key_id;
  std::array<std::uint8_t, 512> buffer{};
  const EncodeResult encoded = encodeInto(*ack, buffer);
  if (!encoded.ok()) return Status::failure(StatusCode::kInvalidArgument, "the ack does not encode");
  Digest256 tag{};
  if (!labelledTag(key, kMapAckLabel, mapAckSignedBytes({buffer.data(), encoded.size}), &tag)) {
    return Status::failure(StatusCode::kUnavailable, "libcrypto HMAC-SHA256 failed");
  }
  std::copy(tag.begin(), tag.end(), std::begin(ack->signature));
  return Status::success();
}

bool verifyMapAck(const HmacKey& key, std::span<const std::uint8_t> encoded) {
  const std::span<const std::uint8_t> signed_bytes = mapAckSignedBytes(encoded);
  if (signed_bytes.empty()) return false;
  return verifyLabelled(key, kMapAckLabel, signed_bytes, encoded.last(kMapSignatureBytes));
}

}  // namespace fidpose::platform
