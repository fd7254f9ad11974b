// Signing an encoded map upload writes HMAC-SHA256 of everything but the signature into its last 32 bytes;
// verification takes exactly those bytes and refuses any change or another key.
#include <catch2/catch.hpp>

#include <vector>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"

using namespace fidpose;
using namespace fidpose::platform;

namespace {

std::vector<std::uint8_t> encodedUpload(int markers) {
  map_upload_t upload{};
  upload.sender_seq = 42;
  upload.key_id = 1;
  upload.version = 3;
  upload.num_markers = markers;
  upload.markers.resize(static_cast<std::size_t>(markers));
  for (int i = 0; i < markers; ++i) {
    upload.markers[static_cast<std::size_t>(i)].id = i;
    upload.markers[static_cast<std::size_t>(i)].side_m = 0.05;
    upload.markers[static_cast<std::size_t>(i)].q_T_M_wxyz[0] = 1.0;
  }
  std::vector<std::uint8_t> bytes(mapUploadEncodedSize(static_cast<std::size_t>(markers)));
  REQUIRE(encodeInto(upload, bytes).ok());
  return bytes;
}

void makeKey(std::uint8_t fill, HmacKey* key) {
  const std::vector<std::uint8_t> bytes(32, fill);
  REQUIRE(key->set(bytes).ok());
}

}  // namespace

TEST_CASE("a signed map upload verifies and carries HMAC of its signed bytes", "[platform_crypto]") {
  HmacKey key;
  makeKey(0x11, &key);
  std::vector<std::uint8_t> bytes = encodedUpload(3);
  CHECK_FALSE(verifyMapUpload(key, bytes));
  REQUIRE(signMapUpload(key, bytes).ok());
  CHECK(verifyMapUpload(key, bytes));
  Digest256 expected{};
  REQUIRE(hmacSha256(key.bytes(), mapUploadSignedBytes(bytes), &expected));
  CHECK(constantTimeEqual(expected, mapUploadSignature(bytes)));
  map_upload_t decoded{};
  REQUIRE(decodeChecked(std::span<const std::uint8_t>(bytes), bytes.size(), &decoded).ok());
  CHECK(constantTimeEqual(expected, std::span<const std::uint8_t>(decoded.signature, 32)));
}

TEST_CASE("any changed byte or another key fails verification", "[platform_crypto]") {
  HmacKey key;
  makeKey(0x11, &key);
  HmacKey other;
  makeKey(0x12, &other);
  std::vector<std::uint8_t> bytes = encodedUpload(2);
  REQUIRE(signMapUpload(key, bytes).ok());
  CHECK_FALSE(verifyMapUpload(other, bytes));
  int refused = 0;
  for (std::size_t i = 0; i < bytes.size(); i += 7) {
    std::vector<std::uint8_t> changed = bytes;
    changed[i] ^= 0x01;
    refused += verifyMapUpload(key, changed) ? 0 : 1;
  }
  CHECK(refused == static_cast<int>((bytes.size() + 6) / 7));
  CHECK_FALSE(verifyMapUpload(key, std::span<const std::uint8_t>(bytes).first(bytes.size() - 1)));
  CHECK_FALSE(verifyMapUpload(key, std::span<const std::uint8_t>(bytes).first(20)));
}

TEST_CASE("signing refuses bytes too short or an empty key", "[platform_crypto]") {
  HmacKey key;
  std::vector<std::uint8_t> bytes = encodedUpload(0);
  CHECK(signMapUpload(key, bytes).code == StatusCode::kInvalidArgument);
  makeKey(0x33, &key);
  std::vector<std::uint8_t> tiny(39, 0);
  CHECK(signMapUpload(key, tiny).code == StatusCode::kInvalidArgument);
}
