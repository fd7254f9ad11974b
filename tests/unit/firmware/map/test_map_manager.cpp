// SPDX-License-Identifier: Apache-2.0
// The map manager's accepted path: an upload is verified, persisted, handed over at takePending and
// survives a restart; the start-up choices (store, initial map, none) and a damaged store.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <fstream>
#include <string>

#include "firmware/map/map_store.hpp"
#include "firmware/map/upload_map.hpp"
#include "platform/lcm/map_messages.hpp"
#include "support/alloc_counter.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;
using namespace fidpose::test;

namespace {

/// The map a node makes of `upload` (the reference for what the manager hands over and stores).
void expectedMap(const map_upload_t& upload, std::size_t capacity, MarkerMap* map) {
  REQUIRE(map->init(capacity).ok());
  REQUIRE(node::markerMapFromUpload(upload, map).accepted());
}

constexpr const char* kInitialMap = R"(fidpose_map: 1
name: "initial"
version: 4
markers:
  - {id: 7, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.1, 0, 0], q_wxyz: [1, 0, 0, 0]}
  - {dots: 3, side_m: 0.08, t_m: [-0.1, 0.2, 0], q_wxyz: [1, 0, 0, 0]}
)";

}  // namespace

TEST_CASE("an accepted upload is acked persisted and taken at a frame boundary", "[firmware_map]") {
  const std::string dir = makeTempDir("accept");
  TestNode node(dir);
  REQUIRE(node.init().ok());
  CHECK(node.version == 0);
  CHECK(node.active.empty());
  platform::HmacKey key;
  makeKey(0x42, &key);
  const map_upload_t upload = makeUpload(20, 0, 100, 5);
  const map_ack_t ack = node.upload(signUpload(upload, key));
  CHECK(ack.accepted);
  CHECK(ack.reason == map_ack_t::REASON_ACCEPTED);
  CHECK(ack.sender_seq == 100);
  CHECK(ack.version == 5);
  CHECK(ack.active_version == 5);
  CHECK(platform::mapAckReasonText(ack) == "accepted");

  // Not in use until the frame path takes it.
  CHECK(node.active.empty());
  CHECK(node.version == 0);
  REQUIRE(node.manager.takePending(&node.active, &node.version));
  CHECK(node.version == 5);
  MarkerMap expected;
  expectedMap(upload, 64, &expected);
  CHECK(node.active == expected);
  CHECK(node.active.size() == 20);
  CHECK_FALSE(node.manager.takePending(&node.active, &node.version));

  const StoredState stored = loadStoredState(node.config.store_path);
  REQUIRE(stored.found);
  CHECK(stored.upload_seq == 100);
  CHECK(stored.floor == 100);
  CHECK_FALSE(stored.fell_back);
  MarkerMap expected_1024;
  expectedMap(upload, 1024, &expected_1024);
  CHECK(stored.map == expected_1024);
}

TEST_CASE("the uploaded map keeps every field of the message", "[firmware_map]") {
  const map_upload_t upload = makeUpload(3, 1, 1, 2);
  MarkerMap map;
  expectedMap(upload, 8, &map);
  REQUIRE(map.size() == 3);
  CHECK(map.version() == 2);
  for (std::size_t i = 0; i < 3; ++i) {
    const MapMarker& m = map.marker(i);
    const map_marker_t& in = upload.markers[i];
    CHECK(m.id == in.id);
    CHECK(m.kind == MarkerKind::kDictionary);
    CHECK(m.dictionary == DictionaryId::DICT_APRILTAG_36h11);
    CHECK(m.side_m == in.side_m);
    CHECK(m.t_T_M.x() == in.t_T_M_m[0]);
    CHECK(m.t_T_M.y() == in.t_T_M_m[1]);
    CHECK(m.q_T_M.w() == Approx(in.q_T_M_wxyz[0]).epsilon(1e-15));
    CHECK(m.q_T_M.z() == Approx(in.q_T_M_wxyz[3]).epsilon(1e-15));
    CHECK(m.has_covariance);
    CHECK(m.cov_T_M(0, 1) == in.cov_T_M[1]);
    CHECK(m.cov_T_M(5, 5) == in.cov_T_M[35]);
  }
  map_upload_t dots = makeUpload(1, 0, 1, 1);
  dots.markers[0].kind = map_marker_t::KIND_DOTS;
  dots.markers[0].dictionary = -1;
  dots.markers[0].id = 4;
  for (double& c : dots.markers[0].cov_T_M) c = 0.0;
  REQUIRE(node::markerMapFromUpload(dots, &map).accepted());
  CHECK(map.findDots(4) == 0);
  CHECK_FALSE(map.marker(0).has_covariance);
}

TEST_CASE("a restarted node uses the stored map and refuses the replayed upload", "[firmware_map]") {
  const std::string dir = makeTempDir("restart");
  platform::HmacKey key;
  makeKey(0x42, &key);
  const map_upload_t first = makeUpload(10, 0, 50, 2);
  const map_upload_t second = makeUpload(12, 1, 60, 3);
  const std::vector<std::uint8_t> second_bytes = signUpload(second, key);
  {
    TestNode node(dir);
    REQUIRE(node.init().ok());
    REQUIRE(node.upload(signUpload(first, key)).accepted);
    REQUIRE(node.upload(second_bytes).accepted);
    // The frame path never took the first one: only the newest is handed over.
    REQUIRE(node.manager.takePending(&node.active, &node.version));
    CHECK(node.version == 3);
    CHECK(node.active.size() == 12);
  }
  TestNode restarted(dir);
  restarted.config.initial_map_path = dir + "/unused.yml";  // the store wins over the initial map
  REQUIRE(restarted.init().ok());
  CHECK(restarted.version == 3);
  MarkerMap expected;
  expectedMap(second, 64, &expected);
  CHECK(restarted.active == expected);
  const map_ack_t replay = restarted.upload(second_bytes);
  CHECK_FALSE(replay.accepted);
  CHECK(replay.reason == map_ack_t::REASON_STALE_SEQUENCE);
  CHECK(replay.active_version == 3);
  const map_ack_t next = restarted.upload(signUpload(makeUpload(4, 0, 61, 4), key));
  CHECK(next.accepted);
}

TEST_CASE("a provisioned store without an upload starts with the initial map or with none",
          "[firmware_map]") {
  const std::string dir = makeTempDir("initial");
  SECTION("initial map file") {
    std::ofstream(dir + "/initial.yml") << kInitialMap;
    TestNode node(dir);
    node.config.initial_map_path = dir + "/initial.yml";
    REQUIRE(node.init().ok());
    CHECK(node.version == 4);
    CHECK(node.active.size() == 2);
    CHECK(node.active.name() == "initial");
    platform::HmacKey key;
    makeKey(0x42, &key);
    CHECK(node.upload(signUpload(makeUpload(2, 0, 1, 4), key)).reason == map_ack_t::REASON_STALE_VERSION);
    CHECK(node.upload(signUpload(makeUpload(2, 0, 1, 5), key)).accepted);
  }
  SECTION("a broken initial map fails init with its line") {
    std::ofstream(dir + "/initial.yml") << "fidpose_map: 1\nname: x\nversion: -3\nmarkers: []\n";
    TestNode node(dir);
    node.config.initial_map_path = dir + "/initial.yml";
    CHECK_FALSE(node.init().ok());
    CHECK(std::string(node.manager.lastError()).find("initial.yml") != std::string::npos);
    CHECK(std::string(node.manager.lastError()).find("line 3") != std::string::npos);
  }
  SECTION("no map at all") {
    TestNode node(dir);
    REQUIRE(node.init().ok());
    CHECK(node.version == 0);
    CHECK(node.active.empty());
    CHECK(node.manager.lastError().empty());
  }
}

TEST_CASE("a store that is not provisioned fails init and nothing is replayed", "[firmware_map]") {
  const std::string dir = makeTempDir("unprovisioned");
  std::ofstream(dir + "/initial.yml") << kInitialMap;
  SECTION("no store files") {
    TestNode node(dir);
    node.config.store_provision_auto = false;
    node.config.initial_map_path = dir + "/initial.yml";
    CHECK(node.init().code == StatusCode::kNotFound);
    const std::string error(node.manager.lastError());
    INFO(error);
    CHECK(error.find("is not provisioned") != std::string::npos);
    CHECK(error.find("--provision") != std::string::npos);
    CHECK(node.active.empty());  // not the initial map either
  }
  SECTION("a store of the old single-file format names its sequence and the way over") {
    std::ofstream(dir + "/map.store") << "fidpose_map_store 1\nsender_seq 4711\nversion 3\nmap_bytes 0\n";
    TestNode node(dir);
    node.config.store_provision_auto = false;
    CHECK(node.init().code == StatusCode::kNotFound);
    const std::string error(node.manager.lastError());
    INFO(error);
    CHECK(error.find("is in the old single-file format (sender_seq 4711)") != std::string::npos);
    CHECK(error.find("--provision --config FILE --seq-floor 4711") != std::string::npos);
  }
  SECTION("the store's directory vanished") {
    TestNode node(dir);
    node.config.store_provision_auto = false;
    node.config.store_path = dir + "/gone/map.store";
    CHECK(node.init().code == StatusCode::kNotFound);
    const std::string error(node.manager.lastError());
    INFO(error);
    CHECK(error.find("gone' cannot be opened: ENOENT") != std::string::npos);
  }
  SECTION("both generation files deleted after uploads: a replay of the old uploads is impossible") {
    platform::HmacKey key;
    makeKey(0x42, &key);
    const std::vector<std::uint8_t> old_upload = signUpload(makeUpload(5, 0, 10, 2), key);
    {
      TestNode node(dir);
      REQUIRE(node.init().ok());
      REQUIRE(node.upload(old_upload).accepted);
    }
    std::remove((dir + "/map.store.a").c_str());
    std::remove((dir + "/map.store.b").c_str());
    TestNode restarted(dir);
    restarted.config.store_provision_auto = false;  // a flying node's config
    CHECK(restarted.init().code == StatusCode::kNotFound);
    // Uploads are refused until the node is provisioned (not silently accepted from sequence 0).
    CHECK(restarted.upload(old_upload).reason == map_ack_t::REASON_BUSY);
  }
}

TEST_CASE("init refuses a config it cannot honour", "[firmware_map]") {
  const std::string dir = makeTempDir("config");
  SECTION("active map of another capacity") {
    TestNode node(dir, 16);
    node.config.max_markers = 32;
    CHECK(node.init().code == StatusCode::kInvalidArgument);
  }
  SECTION("capacity over MAX_MARKERS") {
    TestNode node(dir, 2000);
    CHECK(node.init().code == StatusCode::kInvalidArgument);
  }
  SECTION("missing key") {
    TestNode node(dir);
    node.config.key_path = dir + "/none.hex";
    CHECK(node.init().code == StatusCode::kIoError);
    CHECK(std::string(node.manager.lastError()).find("none.hex") != std::string::npos);
  }
  SECTION("node id 0") {
    TestNode node(dir);
    node.config.node_id = 0;
    CHECK(node.init().code == StatusCode::kInvalidArgument);
  }
  SECTION("a key file open to others") {
    TestNode node(dir);
    REQUIRE(::chmod(node.config.key_path.c_str(), 0644) == 0);
    CHECK_FALSE(node.init().ok());
    const std::string error(node.manager.lastError());
    INFO(error);
    CHECK(error.find("key.hex") != std::string::npos);
    CHECK(error.find("permissions 0644 are too open") != std::string::npos);
  }
}

TEST_CASE("takePending allocates nothing", "[firmware_map][alloc]") {
  if (!allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  const std::string dir = makeTempDir("alloc");
  TestNode node(dir);
  REQUIRE(node.init().ok());
  platform::HmacKey key;
  makeKey(0x42, &key);
  REQUIRE(node.upload(signUpload(makeUpload(30, 1, 7, 7), key)).accepted);
  int taken = 0;
  const AllocationScope scope;
  for (int frame = 0; frame < 100; ++frame)
    taken += node.manager.takePending(&node.active, &node.version) ? 1 : 0;
  CHECK(scope.count() == 0);
  CHECK(taken == 1);
  CHECK(node.version == 7);
}
