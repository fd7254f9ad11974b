// SPDX-License-Identifier: Apache-2.0
// Every refusal of the map manager gives its ack reason and leaves everything as it was: the map in use,
// the pending map, the store file and the sequence (a valid upload afterwards is still accepted).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "platform/crypto/map_upload_signature.hpp"
#include "platform/lcm/map_messages.hpp"
#include "platform/lcm/message_rules.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;
using namespace fidpose::test;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A node that accepted one upload (seq 100, version 5, taken) and has a second one pending (seq 110,
/// version 6), so a refusal could disturb the active map, the pending one and the store.
struct Refusals {
  explicit Refusals(const std::string& tag) : dir(makeTempDir(tag)), node(dir, 16) {
    makeKey(0x42, &key);
    REQUIRE(node.init().ok());
    REQUIRE(node.upload(signUpload(makeUpload(8, 0, 100, 5), key)).accepted);
    REQUIRE(node.manager.takePending(&node.active, &node.version));
    REQUIRE(node.upload(signUpload(makeUpload(9, 1, 110, 6), key)).accepted);
    store_before = storeFiles();
    active_size = node.active.size();
  }

  /// Sends `bytes`, checks the refusal and its reason, and that nothing held changed.
  map_ack_t refused(const std::vector<std::uint8_t>& bytes, std::int8_t reason) {
    const map_ack_t ack = node.upload(bytes);
    CHECK_FALSE(ack.accepted);
    CHECK(static_cast<int>(ack.reason) == static_cast<int>(reason));
    CHECK(ack.active_version == 6);
    CHECK_FALSE(platform::mapAckReasonText(ack).empty());
    CHECK(storeFiles() == store_before);
    CHECK(node.version == 5);
    CHECK(node.active.size() == active_size);
    return ack;
  }

  /// Both generation files of the store, one after the other.
  std::string storeFiles() const {
    return readFile(node.config.store_path + ".a") + "|" + readFile(node.config.store_path + ".b");
  }

  /// After the refusals: the pending map is still the seq 110 one and a newer upload is accepted.
  void stillWorks() {
    REQUIRE(node.manager.takePending(&node.active, &node.version));
    CHECK(node.version == 6);
    CHECK(node.active.size() == 9);
    CHECK(node.upload(signUpload(makeUpload(3, 0, 111, 7), key)).accepted);
  }

  std::string dir;
  TestNode node;
  platform::HmacKey key;
  std::string store_before;
  std::size_t active_size = 0;
};

}  // namespace

TEST_CASE("forged signatures and unknown keys are refused as bad signatures", "[firmware_map]") {
  Refusals r("forged");
  const map_upload_t upload = makeUpload(4, 0, 200, 10);
  SECTION("a changed signature byte") {
    std::vector<std::uint8_t> bytes = signUpload(upload, r.key);
    bytes.back() ^= 0x01;
    r.refused(bytes, map_ack_t::REASON_BAD_SIGNATURE);
  }
  SECTION("a changed map byte after signing") {
    std::vector<std::uint8_t> bytes = signUpload(upload, r.key);
    bytes[60] ^= 0x40;
    r.refused(bytes, map_ack_t::REASON_BAD_SIGNATURE);
  }
  SECTION("no signature") { r.refused(encodeUnsigned(upload), map_ack_t::REASON_BAD_SIGNATURE); }
  SECTION("another key") {
    platform::HmacKey other;
    makeKey(0x43, &other);
    r.refused(signUpload(upload, other), map_ack_t::REASON_BAD_SIGNATURE);
  }
  SECTION("another key id, correctly signed") {
    const map_ack_t ack =
        r.refused(signUpload(makeUpload(4, 0, 200, 10, 2), r.key), map_ack_t::REASON_BAD_SIGNATURE);
    CHECK(ack.sender_seq == 200);  // echoed from the wire, for people reading the channel
    CHECK(ack.version == 10);
  }
  r.stillWorks();
}

TEST_CASE("an unknown key id and a wrong signature get the same unsigned refusal", "[firmware_map]") {
  // No key-id probing: the reason, the text and the (absent) signature are the same whether the key id
  // exists or not.
  Refusals r("probe");
  platform::HmacKey other;
  makeKey(0x43, &other);
  const std::vector<std::uint8_t> unknown_id = signUpload(makeUpload(4, 0, 200, 10, 7), r.key);
  const std::vector<std::uint8_t> wrong_key = signUpload(makeUpload(4, 0, 200, 10, 1), other);
  const map_ack_t a = r.refused(unknown_id, map_ack_t::REASON_BAD_SIGNATURE);
  const map_ack_t b = r.refused(wrong_key, map_ack_t::REASON_BAD_SIGNATURE);
  CHECK(platform::mapAckReasonText(a) == platform::mapAckReasonText(b));
  CHECK(platform::mapAckReasonText(a) == "signature does not verify");
  CHECK(ackUnsigned(a));
  CHECK(ackUnsigned(b));
  CHECK(ackDigestOf(a, unknown_id));
  CHECK(ackDigestOf(b, wrong_key));
  r.stillWorks();
}

TEST_CASE("replayed and older sequences and stale versions are refused", "[firmware_map]") {
  Refusals r("replay");
  SECTION("the same upload again") {
    r.refused(signUpload(makeUpload(9, 1, 110, 6), r.key), map_ack_t::REASON_STALE_SEQUENCE);
  }
  SECTION("an older sequence with a newer version") {
    r.refused(signUpload(makeUpload(4, 0, 105, 9), r.key), map_ack_t::REASON_STALE_SEQUENCE);
  }
  SECTION("a newer sequence with the version in use") {
    r.refused(signUpload(makeUpload(4, 0, 120, 6), r.key), map_ack_t::REASON_STALE_VERSION);
  }
  SECTION("a newer sequence with an older version") {
    r.refused(signUpload(makeUpload(4, 0, 120, 2), r.key), map_ack_t::REASON_STALE_VERSION);
  }
  r.stillWorks();
}

TEST_CASE("oversized uploads are refused as too large", "[firmware_map]") {
  Refusals r("large");
  SECTION("more markers than the node holds") {
    r.refused(signUpload(makeUpload(17, 0, 200, 10), r.key), map_ack_t::REASON_TOO_LARGE);
  }
  SECTION("more bytes than max_markers' upload, before decoding") {
    std::vector<std::uint8_t> bytes(node::maxUploadBytes(r.node.config.max_markers) + 1, 0xff);
    const map_ack_t ack = r.refused(bytes, map_ack_t::REASON_TOO_LARGE);
    CHECK(ackUnsigned(ack));
  }
  SECTION("the limit follows map.max_markers: 16 markers pass the length check, 17 do not") {
    CHECK(node::maxUploadBytes(16) == platform::mapUploadEncodedSize(16));
    // Signed with an unknown key: a length that passes reaches the signature check.
    platform::HmacKey other;
    makeKey(0x43, &other);
    r.refused(signUpload(makeUpload(16, 0, 200, 10), other), map_ack_t::REASON_BAD_SIGNATURE);
    r.refused(signUpload(makeUpload(17, 0, 200, 10), other), map_ack_t::REASON_TOO_LARGE);
  }
  r.stillWorks();
}

TEST_CASE("truncated and malformed bytes are refused as malformed", "[firmware_map]") {
  Refusals r("malformed");
  const std::vector<std::uint8_t> good = signUpload(makeUpload(4, 0, 200, 10), r.key);
  SECTION("empty") { r.refused({}, map_ack_t::REASON_MALFORMED); }
  SECTION("shorter than the fixed fields") {
    r.refused(std::vector<std::uint8_t>(good.begin(), good.begin() + 30), map_ack_t::REASON_MALFORMED);
  }
  SECTION("another message type") {
    std::vector<std::uint8_t> bytes = good;
    bytes[0] ^= 0xff;
    r.refused(bytes, map_ack_t::REASON_MALFORMED);
  }
  SECTION("truncated: signed as it is but its count says more markers") {
    std::vector<std::uint8_t> bytes(good.begin(), good.end() - 200);
    REQUIRE(platform::signMapUpload(r.key, bytes).ok());
    r.refused(bytes, map_ack_t::REASON_MALFORMED);
  }
  SECTION("a negative marker count, signed") {
    std::vector<std::uint8_t> bytes = good;
    bytes[36] = 0xff;  // num_markers, big-endian at offset 36
    REQUIRE(platform::signMapUpload(r.key, bytes).ok());
    r.refused(bytes, map_ack_t::REASON_MALFORMED);
  }
  SECTION("a marker count over MAX_MARKERS, signed") {
    std::vector<std::uint8_t> bytes = good;
    bytes[37] = 0x7f;
    REQUIRE(platform::signMapUpload(r.key, bytes).ok());
    r.refused(bytes, map_ack_t::REASON_TOO_LARGE);
  }
  r.stillWorks();
}

TEST_CASE("non-finite and out-of-range values are refused as invalid values", "[firmware_map]") {
  Refusals r("values");
  map_upload_t upload = makeUpload(4, 0, 200, 10);
  SECTION("NaN position") { upload.markers[2].t_T_M_m[1] = kNaN; }
  SECTION("infinite side") { upload.markers[0].side_m = kInf; }
  SECTION("negative side") { upload.markers[1].side_m = -0.05; }
  SECTION("NaN covariance") { upload.markers[3].cov_T_M[14] = kNaN; }
  SECTION("asymmetric covariance") { upload.markers[3].cov_T_M[2] = 1e-9; }
  SECTION("negative variance") { upload.markers[3].cov_T_M[0] = -1e-9; }
  SECTION("quaternion far from unit norm") { upload.markers[1].q_T_M_wxyz[0] = 2.0; }
  SECTION("quaternion with w < 0") {
    for (double& q : upload.markers[1].q_T_M_wxyz) q = -q;
  }
  SECTION("NaN quaternion") { upload.markers[1].q_T_M_wxyz[2] = kNaN; }
  SECTION("id outside the dictionary") { upload.markers[1].id = 1000; }
  SECTION("unknown dictionary") { upload.markers[1].dictionary = 22; }
  SECTION("unknown kind") { upload.markers[1].kind = 5; }
  SECTION("version zero") { upload.version = 0; }
  const map_ack_t ack = r.refused(signUpload(upload, r.key), map_ack_t::REASON_INVALID_VALUES);
  INFO(std::string(platform::mapAckReasonText(ack)));
  CHECK(platform::mapAckReasonText(ack).size() > 8);
  r.stillWorks();
}

TEST_CASE("a non-finite value is named by its marker and field", "[firmware_map]") {
  Refusals r("named");
  map_upload_t upload = makeUpload(4, 0, 200, 10);
  upload.markers[2].t_T_M_m[1] = kNaN;
  const map_ack_t ack = r.refused(signUpload(upload, r.key), map_ack_t::REASON_INVALID_VALUES);
  CHECK(platform::mapAckReasonText(ack).find("marker 2 (id 2): t_m") == 0);
}

TEST_CASE("duplicate marker ids are refused", "[firmware_map]") {
  Refusals r("duplicate");
  map_upload_t upload = makeUpload(4, 0, 200, 10);
  upload.markers[3].id = 1;
  const map_ack_t ack = r.refused(signUpload(upload, r.key), map_ack_t::REASON_DUPLICATE_MARKER);
  CHECK(platform::mapAckReasonText(ack).find("marker 3") == 0);
  // The same id in another dictionary is another marker.
  upload.markers[3].dictionary = 20;
  CHECK(r.node.upload(signUpload(upload, r.key)).accepted);
}

TEST_CASE("a store whose directory vanished refuses the upload and keeps the old map", "[firmware_map]") {
  const std::string dir = makeTempDir("storage");
  TestNode node(dir, 16);
  node.config.store_path = dir + "/state/map.store";
  REQUIRE(node.init().ok());  // map.store_provision: auto created state/
  platform::HmacKey key;
  makeKey(0x42, &key);
  REQUIRE(system(("rm -rf " + dir + "/state").c_str()) == 0);
  const map_ack_t ack = node.upload(signUpload(makeUpload(3, 0, 5, 2), key));
  CHECK_FALSE(ack.accepted);
  CHECK(ack.reason == map_ack_t::REASON_STORAGE_FAILED);
  INFO(platform::mapAckReasonText(ack));
  CHECK(platform::mapAckReasonText(ack).find("creating gen 2 (floor) failed: ENOENT ('map.store.") !=
        std::string_view::npos);
  // The ack has room for the file's name; the whole path is in the store's error.
  const std::string why(node.manager.lastStoreError());
  CHECK(why.find("map store: creating '" + dir + "/state/map.store.") == 0);
  CHECK(why.find(".tmp' failed: ENOENT (No such file or directory)") != std::string::npos);
  CHECK(ack.active_version == 0);
  CHECK_FALSE(node.manager.takePending(&node.active, &node.version));
  CHECK_FALSE(node.manager.storeInDoubt());
  // Nothing reached the disk, so the refused upload consumed no sequence: it is accepted once the store
  // can be written again.
  REQUIRE(system(("mkdir -p " + dir + "/state").c_str()) == 0);
  CHECK(node.upload(signUpload(makeUpload(3, 0, 5, 2), key)).accepted);
}
