// SPDX-License-Identifier: Apache-2.0
// Map upload protocol v2 at the map manager: signed acks (the upload's key, the node id, the upload's
// digest), uploads for another node refused, two keys with a sequence each (rotation), no key at all, and
// the ack rate limit.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "platform/clock/monotonic_clock.hpp"
#include "platform/lcm/map_messages.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;
using namespace fidpose::test;

TEST_CASE("an accepted upload gets an ack signed with its key over the node id and its digest",
          "[firmware_map][protocol]") {
  const std::string dir = makeTempDir("signed_ack");
  TestNode node(dir, 16);
  node.config.node_id = 7;
  REQUIRE(node.init().ok());
  platform::HmacKey key;
  makeKey(0x42, &key);
  platform::HmacKey other;
  makeKey(0x43, &other);
  const std::vector<std::uint8_t> bytes = signUpload(makeUpload(4, 0, 100, 3, 1, 7), key);
  const map_ack_t ack = node.upload(bytes);
  REQUIRE(ack.accepted);
  CHECK(ack.node_id == 7);
  CHECK(ack.sender_seq == 100);
  CHECK(ack.version == 3);
  CHECK(ackDigestOf(ack, bytes));
  CHECK(ackSignedWith(ack, key, 1));
  CHECK_FALSE(ackSignedWith(ack, other, 1));
  // Any change to what the ack says breaks its signature.
  map_ack_t changed = ack;
  changed.reason = map_ack_t::REASON_STALE_SEQUENCE;
  CHECK_FALSE(ackSignedWith(changed, key, 1));
  changed = ack;
  changed.node_id = 8;
  CHECK_FALSE(ackSignedWith(changed, key, 1));
  changed = ack;
  changed.upload_sha256[5] ^= 1;
  CHECK_FALSE(ackSignedWith(changed, key, 1));
  // A refusal after the signature verified (a replay) is signed too.
  const map_ack_t replay = node.upload(bytes);
  CHECK(replay.reason == map_ack_t::REASON_STALE_SEQUENCE);
  CHECK(ackSignedWith(replay, key, 1));
}

TEST_CASE("an upload signed for another node is refused by a node that shares the key",
          "[firmware_map][protocol]") {
  const std::string dir = makeTempDir("wrong_node");
  TestNode node_b(dir, 16);
  node_b.config.node_id = 2;
  REQUIRE(node_b.init().ok());
  platform::HmacKey key;
  makeKey(0x42, &key);
  const std::vector<std::uint8_t> for_a = signUpload(makeUpload(4, 0, 100, 3, 1, 1), key);
  const map_ack_t ack = node_b.upload(for_a);
  CHECK_FALSE(ack.accepted);
  CHECK(ack.reason == map_ack_t::REASON_WRONG_NODE);
  CHECK(platform::mapAckReasonText(ack) == "signed for node 1, this is node 2");
  CHECK(ack.node_id == 2);
  CHECK(ackSignedWith(ack, key, 1));
  CHECK(ack.active_version == 0);
  CHECK_FALSE(node_b.manager.takePending(&node_b.active, &node_b.version));
  // Changing node_id without re-signing does not help: the node id is signed.
  std::vector<std::uint8_t> retargeted = for_a;
  retargeted[31] = 2;  // node_id, big-endian at offset 28
  CHECK(node_b.upload(retargeted).reason == map_ack_t::REASON_BAD_SIGNATURE);
  // The same map signed for node 2 is taken.
  CHECK(node_b.upload(signUpload(makeUpload(4, 0, 100, 3, 1, 2), key)).accepted);
}

TEST_CASE("two keys rotate, each with its own sender sequence", "[firmware_map][protocol]") {
  const std::string dir = makeTempDir("rotation");
  TestNode node(dir, 16);
  node.config.next_key_path = writeKeyFile(dir, "next.hex", 0x77);
  node.config.next_key_id = 2;
  REQUIRE(node.init().ok());
  CHECK(node.manager.keysLoaded() == 2);
  platform::HmacKey current;
  makeKey(0x42, &current);
  platform::HmacKey next;
  makeKey(0x77, &next);
  CHECK(node.upload(signUpload(makeUpload(4, 0, 1000, 3, 1), current)).accepted);
  // The next key's sequence starts on its own: 5 is below the current key's 1000 and is accepted.
  const map_ack_t with_next = node.upload(signUpload(makeUpload(4, 1, 5, 4, 2), next));
  CHECK(with_next.accepted);
  CHECK(ackSignedWith(with_next, next, 2));
  CHECK_FALSE(ackSignedWith(with_next, current, 1));
  // Each sequence guards its own key: replays under either are refused.
  CHECK(node.upload(signUpload(makeUpload(4, 1, 5, 9, 2), next)).reason == map_ack_t::REASON_STALE_SEQUENCE);
  CHECK(node.upload(signUpload(makeUpload(4, 1, 1000, 9, 1), current)).reason ==
        map_ack_t::REASON_STALE_SEQUENCE);
  // A key signs only under its own id.
  CHECK(node.upload(signUpload(makeUpload(4, 1, 2000, 9, 2), current)).reason ==
        map_ack_t::REASON_BAD_SIGNATURE);

  SECTION("the old key revoked: only the next key is configured") {
    TestNode revoked(dir, 16);
    revoked.config.key_path = node.config.next_key_path;
    revoked.config.key_id = 2;
    REQUIRE(revoked.init().ok());
    CHECK(revoked.manager.keysLoaded() == 1);
    const map_ack_t old_key = revoked.upload(signUpload(makeUpload(4, 0, 5000, 20, 1), current));
    CHECK(old_key.reason == map_ack_t::REASON_BAD_SIGNATURE);
    CHECK(ackUnsigned(old_key));
    CHECK(revoked.upload(signUpload(makeUpload(4, 0, 5000, 20, 2), next)).accepted);
  }
  SECTION("the two key ids must differ") {
    TestNode same(dir, 16);
    same.config.next_key_path = node.config.next_key_path;
    same.config.next_key_id = 1;
    CHECK_FALSE(same.init().ok());
  }
}

TEST_CASE("with no key, no key file is read and every upload is refused", "[firmware_map][protocol]") {
  const std::string dir = makeTempDir("no_key");
  TestNode node(dir, 16);
  node.config.key_path = "";
  REQUIRE(node.init().ok());
  CHECK(node.manager.keysLoaded() == 0);
  platform::HmacKey key;
  makeKey(0x42, &key);
  const map_ack_t ack = node.upload(signUpload(makeUpload(4, 0, 100, 3), key));
  CHECK_FALSE(ack.accepted);
  CHECK(ack.reason == map_ack_t::REASON_BAD_SIGNATURE);
  CHECK(ackUnsigned(ack));
}

TEST_CASE("acks are rate-limited: refusals over the rate are counted and not answered",
          "[firmware_map][protocol]") {
  const std::string dir = makeTempDir("rate");
  TestNode node(dir, 16);
  node.config.max_acks_per_s = 3;
  REQUIRE(node.init().ok());
  const std::vector<std::uint8_t> junk(100, 0xab);
  map_ack_t ack{};
  const std::int64_t t0 = platform::monotonicNs() + 10'000'000'000;  // after init: the bucket is full
  int answered = 0;
  for (int i = 0; i < 10; ++i) answered += node.manager.handleUpload(junk, &ack, t0) ? 1 : 0;
  CHECK(answered == 3);
  CHECK(node.manager.uploadsDropped() == 7);
  // A third of a second later one token is back, and only one.
  CHECK(node.manager.handleUpload(junk, &ack, t0 + 340'000'000));
  CHECK_FALSE(node.manager.handleUpload(junk, &ack, t0 + 340'000'000));
  CHECK(node.manager.uploadsDropped() == 8);
  // With the bucket empty, a valid upload is still checked, taken and answered.
  platform::HmacKey key;
  makeKey(0x42, &key);
  const std::vector<std::uint8_t> valid = signUpload(makeUpload(4, 0, 100, 3), key);
  REQUIRE(node.manager.handleUpload(valid, &ack, t0 + 340'000'000));
  CHECK(ack.accepted);
  CHECK(ackSignedWith(ack, key, 1));
  MarkerMap taken;
  REQUIRE(taken.init(16).ok());
  std::int32_t version = -1;
  CHECK(node.manager.takePending(&taken, &version));
  CHECK(version == 3);
  // Its replay is refused, and without a token not answered.
  CHECK_FALSE(node.manager.handleUpload(valid, &ack, t0 + 340'000'000));
  CHECK(node.manager.uploadsDropped() == 9);
  CHECK_FALSE(node.manager.takePending(&taken, &version));
  // After a long quiet time the bucket holds at most its capacity.
  answered = 0;
  for (int i = 0; i < 10; ++i)
    answered += node.manager.handleUpload(junk, &ack, t0 + 100'000'000'000) ? 1 : 0;
  CHECK(answered == 3);
}
