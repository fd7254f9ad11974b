// SPDX-License-Identifier: Apache-2.0
// `fidpose map upload`: the message it builds from a map file is signed so that a node accepts it and
// hands over the same markers; its argument and input errors come before anything is sent.
#include <catch2/catch.hpp>

#include <fstream>

#include <sys/stat.h>
#include <string>

#include "map/map_yaml.hpp"
#include "platform/crypto/hmac_sha256.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/map/map_command.hpp"
#include "tools/map/map_upload_message.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;
using namespace fidpose::tools;

namespace {

constexpr const char* kMapText = R"(fidpose_map: 1
name: "tool test"
version: 9
markers:
  - {id: 7, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.1, 0, 0], q_wxyz: [1, 0, 0, 0]}
  - {dots: 3, side_m: 0.08, t_m: [-0.1, 0.2, 0], q_wxyz: [-0.6, 0.8, 0, 0]}
  - id: 9
    dictionary: DICT_APRILTAG_36h11
    side_m: 0.1
    t_m: [0, 0.25, 0.003]
    q_wxyz: [0.7071067811865476, 0.7071067811865476, 0, 0]
    cov: [[1e-8, 0, 0, 0, 0, 0], [0, 1e-8, 0, 0, 0, 0], [0, 0, 4e-8, 0, 0, 0],
          [0, 0, 0, 1e-6, 0, 0], [0, 0, 0, 0, 1e-6, 0], [0, 0, 0, 0, 0, 1e-6]]
)";

int runMap(const std::vector<std::string>& args) { return mapSubcommand().run(args); }

}  // namespace

TEST_CASE("a map file built and signed by the tool is accepted by a node unchanged",
          "[firmware_map][tools]") {
  MarkerMap map;
  REQUIRE(parseMarkerMap(kMapText, &map).ok());
  MapUploadFields fields;
  fields.version = 9;
  fields.sender_seq = wallClockSequence();
  fields.key_id = 1;
  platform::HmacKey key;
  test::makeKey(0x42, &key);
  const map_upload_t upload = buildMapUpload(map, fields);
  CHECK(upload.num_markers == 3);
  CHECK(upload.markers[1].kind == map_marker_t::KIND_DOTS);
  CHECK(upload.markers[1].dictionary == -1);
  CHECK(upload.markers[1].q_T_M_wxyz[0] == 0.6);  // sent with w >= 0: the same rotation
  CHECK(upload.markers[1].q_T_M_wxyz[1] == -0.8);

  test::TestNode node(test::makeTempDir("tool"), 16);
  REQUIRE(node.init().ok());
  const std::vector<std::uint8_t> sent = encodeSignedMapUpload(upload, key);
  const map_ack_t ack = node.upload(sent);
  REQUIRE(ack.accepted);
  CHECK(ack.sender_seq == fields.sender_seq);
  // The tool takes that ack as the answer to its upload, and nothing that differs from it.
  {
    std::vector<std::uint8_t> ack_bytes(platform::MessageRules<map_ack_t>::encodedSize());
    REQUIRE(platform::encodeInto(ack, ack_bytes).ok());
    platform::Digest256 digest{};
    REQUIRE(platform::sha256(sent, &digest));
    map_ack_t seen{};
    CHECK(checkMapAck(ack_bytes, key, fields, digest, &seen).empty());
    MapUploadFields other_node = fields;
    other_node.node_id = 2;
    CHECK(checkMapAck(ack_bytes, key, other_node, digest, &seen) == "from node 1, not node 2");
    MapUploadFields other_seq = fields;
    other_seq.sender_seq += 1;
    CHECK_FALSE(checkMapAck(ack_bytes, key, other_seq, digest, &seen).empty());
    platform::Digest256 other_digest = digest;
    other_digest[0] ^= 1;
    CHECK(checkMapAck(ack_bytes, key, fields, other_digest, &seen) ==
          "answers another upload (SHA-256 differs)");
    CHECK(checkMapAck(std::span<const std::uint8_t>(ack_bytes).first(40), key, fields, digest, &seen)
              .find("does not decode") == 0);
  }
  REQUIRE(node.manager.takePending(&node.active, &node.version));
  CHECK(node.version == 9);
  REQUIRE(node.active.size() == map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const MapMarker& sent = map.marker(i);
    const MapMarker& got = node.active.marker(i);
    CHECK(got.id == sent.id);
    CHECK(got.kind == sent.kind);
    CHECK(got.side_m == sent.side_m);
    CHECK(got.t_T_M == sent.t_T_M);
    CHECK(std::abs(got.q_T_M.dot(sent.q_T_M)) == Approx(1.0).epsilon(1e-15));
    CHECK(got.has_covariance == sent.has_covariance);
    CHECK(got.cov_T_M == sent.cov_T_M);
  }
  CHECK(node.active.marker(0).dictionary == DictionaryId::DICT_6X6_250);
  CHECK(node.active.marker(2).dictionary == DictionaryId::DICT_APRILTAG_36h11);

  platform::HmacKey other;
  test::makeKey(0x24, &other);
  fields.sender_seq += 1;
  fields.version = 10;
  CHECK(node.upload(encodeSignedMapUpload(buildMapUpload(map, fields), other)).reason ==
        map_ack_t::REASON_BAD_SIGNATURE);
}

TEST_CASE("the tool refuses to build an upload without a positive version and sequence",
          "[firmware_map][tools]") {
  MarkerMap map;
  REQUIRE(parseMarkerMap(kMapText, &map).ok());
  MapUploadFields fields;
  fields.sender_seq = 1;
  fields.version = 0;
  CHECK_THROWS_AS(buildMapUpload(map, fields), ToolError);
  fields.version = 1;
  fields.sender_seq = 0;
  CHECK_THROWS_AS(buildMapUpload(map, fields), ToolError);
}

TEST_CASE("map upload argument errors are usage errors", "[firmware_map][tools]") {
  CHECK_THROWS_AS(runMap({}), UsageError);
  CHECK_THROWS_AS(runMap({"download", "m.yml"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "a.yml", "b.yml", "--key", "k"}), UsageError);
  CHECK_THROWS_WITH(runMap({"upload", "m.yml"}), Catch::Contains("--key"));
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--timeout", "-1"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--timeout", "soon"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--seq", "0"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--seq", "12x"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--map-version", "0"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--prefix", "9bad"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--frobnicate"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--node", "0"}), UsageError);
  CHECK_THROWS_AS(runMap({"upload", "m.yml", "--key", "k", "--key-id", "0"}), UsageError);
  CHECK(runMap({"--help"}) == 0);
}

TEST_CASE("map upload input errors name the file before anything is sent", "[firmware_map][tools]") {
  const std::string dir = test::makeTempDir("tool_inputs");
  const std::string key = test::writeKeyFile(dir, "key.hex", 0x42);
  const std::string map_path = dir + "/map.yml";
  std::ofstream(map_path) << kMapText;
  SECTION("missing map") {
    CHECK_THROWS_WITH(runMap({"upload", dir + "/none.yml", "--key", key}), Catch::Contains("none.yml"));
  }
  SECTION("short key") {
    std::ofstream(dir + "/short.hex") << "abcdef\n";
    REQUIRE(::chmod((dir + "/short.hex").c_str(), 0600) == 0);
    CHECK_THROWS_WITH(runMap({"upload", map_path, "--key", dir + "/short.hex"}),
                      Catch::Contains("shorter than 32 bytes"));
  }
  SECTION("a key others can read") {
    REQUIRE(::chmod(key.c_str(), 0644) == 0);
    CHECK_THROWS_WITH(runMap({"upload", map_path, "--key", key}),
                      Catch::Contains("permissions 0644 are too open"));
  }
  SECTION("a map of version 0 without --map-version") {
    std::ofstream(dir + "/v0.yml") << "fidpose_map: 1\nname: x\nversion: 0\nmarkers: []\n";
    CHECK_THROWS_WITH(runMap({"upload", dir + "/v0.yml", "--key", key}), Catch::Contains("--map-version"));
  }
}

TEST_CASE("ack reasons have names and the default sequence increases", "[firmware_map][tools]") {
  CHECK(mapAckReasonName(map_ack_t::REASON_STALE_SEQUENCE) == "stale sequence");
  CHECK(mapAckReasonName(map_ack_t::REASON_BAD_SIGNATURE) == "bad signature");
  CHECK(mapAckReasonName(100) == "unknown reason");
  const std::int64_t a = wallClockSequence();
  std::int64_t b = wallClockSequence();
  while (b == a) b = wallClockSequence();
  CHECK(b > a);
  CHECK(a > 1600000000000000);  // microseconds since the epoch, after 2020
}
