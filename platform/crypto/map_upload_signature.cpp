#include "platform/crypto/map_upload_signature.hpp"

#include <algorithm>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/lcm/map_messages.hpp"

namespace fidpose::platform {

static_assert(kMapSignatureBytes == kSha256Bytes, "the map upload signature is one HMAC-SHA256 tag");

Status signMapUpload(const HmacKey& key, std::span<std::uint8_t> encoded) {
  const std::span<const std::uint8_t> signed_bytes = mapUploadSignedBytes(encoded);
  if (signed_bytes.empty()) {
    return Status::failure(StatusCode::kInvalidArgument, "encoded map upload too short to sign");
  }
  if (key.empty()) return Status::failure(StatusCode::kInvalidArgument, "no key to sign with");
  Digest256 tag{};
  if (!hmacSha256(key.bytes(), signed_bytes, &tag)) {
    return Status::failure(StatusCode::kUnavailable, "libcrypto HMAC-SHA256 failed");
  }
  std::copy(tag.begin(), tag.end(), encoded.end() - static_cast<std::ptrdiff_t>(kMapSignatureBytes));
  return Status::success();
}

bool verifyMapUpload(const HmacKey& key, std::span<const std::uint8_t> encoded) {
  const std::span<const std::uint8_t> signed_bytes = mapUploadSignedBytes(encoded);
  const std::span<const std::uint8_t> signature = mapUploadSignature(encoded);
  if (signed_bytes.empty() || signature.empty() || key.empty()) return false;
#ifdef FIDPOSE_FUZZ_SKIP_HMAC
  // Fuzz builds only (the fuzz preset, tests/fuzz/CMakeLists.txt): any signature passes, so that the
  // fuzzer reaches the checks behind this one.
  return true;
#endif
  Digest256 tag{};
  if (!hmacSha256(key.bytes(), signed_bytes, &tag)) return false;
  return constantTimeEqual(tag, signature);
}

}  // namespace fidpose::platform
