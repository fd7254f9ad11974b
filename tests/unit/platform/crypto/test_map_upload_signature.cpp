// SPDX-License-Identifier: Apache-2.0
// Signing an encoded map upload writes HMAC-SHA256 of the protocol label and everything but the signature
// into its last 32 bytes; verification takes exactly those bytes and refuses any change or another key.
// Acks are signed under their own label; the key ring picks the key by key id and checks the node id.
#include <catch2/catch.hpp>

#include <vector>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/crypto/map_keys.hpp"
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
  // HMAC of the protocol label and the encoding without the signature, computed over one buffer.
  std::vector<std::uint8_t> labelled(kMapUploadLabel.begin(), kMapUploadLabel.end());
  const std::span<const std::uint8_t> signed_bytes = mapUploadSignedBytes(bytes);
  labelled.insert(labelled.end(), signed_bytes.begin(), signed_bytes.end());
  CHECK(labelled.size() == 22 + bytes.size() - 32);
  CHECK(labelled[21] == 0);
  Digest256 expected{};
  REQUIRE(hmacSha256(key.bytes(), labelled, &expected));
  CHECK(constantTimeEqual(expected, mapUploadSignature(bytes)));
  // Version 1's signature (no label) does not verify.
  Digest256 unlabelled{};
  REQUIRE(hmacSha256(key.bytes(), signed_bytes, &unlabelled));
  std::vector<std::uint8_t> v1 = bytes;
  std::copy(unlabelled.begin(), unlabelled.end(), v1.end() - 32);
  CHECK_FALSE(verifyMapUpload(key, v1));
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

TEST_CASE("an ack is signed under its own label over every field", "[platform_crypto]") {
  HmacKey key;
  makeKey(0x21, &key);
  map_ack_t ack{};
  ack.sender_seq = 9;
  ack.version = 4;
  ack.accepted = 1;
  ack.node_id = 3;
  ack.upload_sha256[0] = 0xaa;
  setMapAckReasonText("accepted", &ack);
  REQUIRE(signMapAck(key, 5, &ack).ok());
  CHECK(ack.key_id == 5);
  std::vector<std::uint8_t> bytes(MessageRules<map_ack_t>::encodedSize());
  REQUIRE(encodeInto(ack, bytes).ok());
  CHECK(verifyMapAck(key, bytes));
  HmacKey other;
  makeKey(0x22, &other);
  CHECK_FALSE(verifyMapAck(other, bytes));
  int refused = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<std::uint8_t> changed = bytes;
    changed[i] ^= 0x10;
    refused += verifyMapAck(key, changed) ? 0 : 1;
  }
  CHECK(refused == static_cast<int>(bytes.size()));
  // An upload's signature never passes for an ack's, nor the reverse: the labels differ.
  std::vector<std::uint8_t> as_upload = bytes;
  REQUIRE(signMapUpload(key, as_upload).ok());
  CHECK_FALSE(verifyMapAck(key, as_upload));
  CHECK_FALSE(verifyMapUpload(key, bytes));
  CHECK(signMapAck(key, 0, &ack).code == StatusCode::kInvalidArgument);
}

TEST_CASE("the key ring picks the key by key id and checks the node id", "[platform_crypto]") {
  MapKeyRing ring;
  std::vector<std::uint8_t> current(32, 0x31);
  std::vector<std::uint8_t> next(32, 0x32);
  REQUIRE(ring.add(1, current).ok());
  REQUIRE(ring.add(2, next).ok());
  CHECK(ring.add(3, next).code == StatusCode::kInvalidArgument);  // full
  CHECK(ring.slotOf(2) == 1);
  CHECK(ring.slotOf(3) == -1);
  HmacKey k1;
  REQUIRE(k1.set(current).ok());
  HmacKey k2;
  REQUIRE(k2.set(next).ok());
  const auto signedFor = [](std::int32_t key_id, std::int32_t node_id, const HmacKey& key) {
    map_upload_t upload{};
    upload.sender_seq = 1;
    upload.key_id = key_id;
    upload.node_id = node_id;
    upload.version = 1;
    std::vector<std::uint8_t> bytes(mapUploadEncodedSize(0));
    REQUIRE(encodeInto(upload, bytes).ok());
    REQUIRE(signMapUpload(key, bytes).ok());
    return bytes;
  };
  MapUploadCheck check = authenticateMapUpload(ring, 7, signedFor(2, 7, k2));
  CHECK(check.result == MapUploadAuth::kVerified);
  CHECK(check.slot == 1);
  CHECK(check.header.node_id == 7);
  CHECK(authenticateMapUpload(ring, 7, signedFor(1, 7, k1)).slot == 0);
  CHECK(authenticateMapUpload(ring, 8, signedFor(1, 7, k1)).result == MapUploadAuth::kWrongNode);
  CHECK(authenticateMapUpload(ring, 7, signedFor(1, 7, k2)).result == MapUploadAuth::kBadSignature);
  check = authenticateMapUpload(ring, 7, signedFor(9, 7, k1));
  CHECK(check.result == MapUploadAuth::kBadSignature);
  CHECK(check.slot == -1);
  // Signed with the throwaway key an unknown key id is checked with (all zeros): still refused.
  HmacKey zeros;
  REQUIRE(zeros.set(std::vector<std::uint8_t>(32, 0)).ok());
  CHECK(authenticateMapUpload(ring, 7, signedFor(9, 7, zeros)).result == MapUploadAuth::kBadSignature);
  CHECK(authenticateMapUpload(ring, 7, std::vector<std::uint8_t>(10, 0)).result ==
        MapUploadAuth::kNotAnUpload);
  ring.clear();
  CHECK(authenticateMapUpload(ring, 7, signedFor(1, 7, k1)).result == MapUploadAuth::kBadSignature);
}
