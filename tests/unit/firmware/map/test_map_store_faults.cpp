// SPDX-License-Identifier: Apache-2.0
// The map store under disk faults (through the store's file system seam, faulty_store.hpp) and damage at
// rest: each fault gives a clear refusal (STORAGE_FAILED naming the step and errno) or a flag, the node
// keeps the map it has, and neither a fallback nor a refused write lowers a replay floor.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "faulty_store.hpp"
#include "firmware/map/map_store_files.hpp"
#include "platform/lcm/map_messages.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;
using namespace fidpose::test;
using Op = FaultyStoreSyscalls::Op;

namespace {

/// A node that accepted two uploads (seq 100 version 5, then seq 110 version 6, taken): the store's newest
/// generation (4, in .a) holds version 6, the previous one (3, in .b) version 5, both with floor 110.
struct StoreBench {
  explicit StoreBench(const std::string& tag) : dir(makeTempDir(tag)) {
    makeKey(0x42, &key);
    first = signUpload(makeUpload(8, 0, 100, 5), key);
    second = signUpload(makeUpload(9, 1, 110, 6), key);
    node = std::make_unique<TestNode>(dir, 16);
    node->config.store_syscalls = &faults;
    REQUIRE(node->init().ok());
    REQUIRE(node->upload(first).accepted);
    REQUIRE(node->upload(second).accepted);
    REQUIRE(node->manager.takePending(&node->active, &node->version));
    REQUIRE(node->version == 6);
    files_before = storeFiles();
  }

  std::string storeFiles() const { return readFile(store() + ".a") + "|" + readFile(store() + ".b"); }
  std::string store() const { return dir + "/map.store"; }

  /// An upload refused with STORAGE_FAILED whose text holds `text`; the node keeps version 6.
  void storageRefused(const std::vector<std::uint8_t>& bytes, const std::string& text) {
    const map_ack_t ack = node->upload(bytes);
    const std::string reason(platform::mapAckReasonText(ack));
    INFO(reason);
    CHECK_FALSE(ack.accepted);
    CHECK(ack.reason == map_ack_t::REASON_STORAGE_FAILED);
    CHECK(reason.find(text) != std::string::npos);
    CHECK(ack.active_version == 6);
    CHECK_FALSE(node->manager.takePending(&node->active, &node->version));
    CHECK(node->version == 6);
    CHECK(node->active.size() == 9);
  }

  /// The node started again on the store (real file system, no automatic provisioning).
  std::unique_ptr<TestNode> restart() const {
    auto again = std::make_unique<TestNode>(dir, 16);
    again->config.store_provision_auto = false;
    again->init();
    return again;
  }

  std::string dir;
  platform::HmacKey key;
  FaultyStoreSyscalls faults;
  std::vector<std::uint8_t> first;
  std::vector<std::uint8_t> second;
  std::unique_ptr<TestNode> node;
  std::string files_before;
};

std::vector<std::uint8_t> nextUpload(const platform::HmacKey& key, std::int64_t seq, std::int32_t version) {
  return signUpload(makeUpload(4, 0, seq, version), key);
}

void flipBit(const std::string& path, long from_end) {
  std::string bytes = readFile(path);
  REQUIRE(bytes.size() > static_cast<std::size_t>(from_end));
  bytes[bytes.size() - static_cast<std::size_t>(from_end)] ^= 0x04;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/// A restarted node refuses replays of both earlier uploads and takes a new one.
void refusesReplays(StoreBench& b, TestNode& node, std::int32_t active_version) {
  CHECK(node.upload(b.second).reason == map_ack_t::REASON_STALE_SEQUENCE);
  CHECK(node.upload(b.first).reason == map_ack_t::REASON_STALE_SEQUENCE);
  const map_ack_t next = node.upload(nextUpload(b.key, 111, active_version + 1));
  CHECK(next.accepted);
}

}  // namespace

TEST_CASE("write faults before the rename refuse the upload and change nothing", "[firmware_map][faults]") {
  StoreBench b("faults_clean");
  const std::vector<std::uint8_t> upload = nextUpload(b.key, 120, 7);
  SECTION("ENOSPC while writing") {
    b.faults.failOn(Op::kWrite, ENOSPC);
    b.storageRefused(upload, "writing gen 4 (floor) failed: ENOSPC");
  }
  SECTION("EIO from fsync of the file") {
    b.faults.failOn(Op::kFsyncFile, EIO);
    b.storageRefused(upload, "fsync of gen 4 (floor) failed: EIO");
  }
  SECTION("a read-only file system") {
    b.faults.readOnly(true);
    b.storageRefused(upload, "creating gen 4 (floor) failed: EROFS");
  }
  CHECK(b.faults.failures() > 0);
  CHECK(b.storeFiles() == b.files_before);
  CHECK_FALSE(b.node->manager.storeInDoubt());
  // Nothing reached the disk: the same upload is accepted once the disk works again.
  b.faults.clear();
  CHECK(b.node->upload(upload).accepted);
}

TEST_CASE("a write that fails after the floor is raised keeps the floor", "[firmware_map][faults]") {
  StoreBench b("faults_step2");
  const std::vector<std::uint8_t> upload = nextUpload(b.key, 120, 7);
  SECTION("ENOSPC while writing the map") {
    b.faults.failOn(Op::kWrite, ENOSPC, 1);
    b.storageRefused(upload, "writing gen 5 failed: ENOSPC");
  }
  SECTION("EIO from fsync of the map's file") {
    b.faults.failOn(Op::kFsyncFile, EIO, 1);
    b.storageRefused(upload, "fsync of gen 5 failed: EIO");
  }
  CHECK_FALSE(b.node->manager.storeInDoubt());
  b.faults.clear();
  // The floor reached the disk before the map failed: sequence 120 is spent, here and after a restart.
  CHECK(b.node->upload(upload).reason == map_ack_t::REASON_STALE_SEQUENCE);
  const StoredState stored = loadStoredState(b.store());
  CHECK(stored.floor == 120);
  CHECK(stored.upload_seq == 110);
  CHECK(b.node->upload(nextUpload(b.key, 121, 7)).accepted);
}

TEST_CASE("a failed directory fsync refuses the upload and a restart uses the map in use",
          "[firmware_map][faults]") {
  StoreBench b("faults_dir");
  const std::vector<std::uint8_t> upload = nextUpload(b.key, 120, 7);
  SECTION("after the floor's rename") {
    b.faults.failOn(Op::kFsyncDir, EIO, 0, 1);
    b.storageRefused(upload, "fsync of the directory of gen 4 (floor) failed: EIO");
  }
  SECTION("after the map's rename") {
    b.faults.failOn(Op::kFsyncDir, EIO, 1, 1);
    b.storageRefused(upload, "fsync of the directory of gen 5 failed: EIO");
  }
  SECTION("opening the directory after the map's rename") {
    b.faults.failOn(Op::kOpenDir, EMFILE, 1, 1);
    b.storageRefused(upload, "opening the directory of gen 5 failed: EMFILE");
  }
  // In doubt: later uploads are refused until a restart, even with the disk working again.
  CHECK(b.node->manager.storeInDoubt());
  b.faults.clear();
  const map_ack_t later = b.node->upload(nextUpload(b.key, 130, 8));
  CHECK(later.reason == map_ack_t::REASON_STORAGE_FAILED);
  CHECK(platform::mapAckReasonText(later).find("in doubt") != std::string_view::npos);
  CHECK(b.node->version == 6);

  // What a restart finds is what was acked: version 6, never the refused version 7; the floor holds 120.
  std::unique_ptr<TestNode> again = b.restart();
  INFO(std::string(again->manager.lastError()));
  REQUIRE(again->manager.lastError().empty());
  CHECK(again->version == 6);
  CHECK_FALSE(again->manager.storeInDoubt());
  const StoredState stored = loadStoredState(b.store());
  CHECK(stored.upload_seq == 110);
  CHECK(stored.floor == 120);
  CHECK(again->upload(upload).reason == map_ack_t::REASON_STALE_SEQUENCE);
  CHECK(again->upload(nextUpload(b.key, 130, 8)).accepted);
}

TEST_CASE("a damaged generation falls back to the other with a flag and no lower floor",
          "[firmware_map][faults]") {
  StoreBench b("faults_flip");
  b.node.reset();
  SECTION("a flipped bit in the newest generation's upload") {
    flipBit(b.store() + ".a", 100);
    std::unique_ptr<TestNode> node = b.restart();
    INFO(std::string(node->manager.lastError()));
    REQUIRE(node->manager.lastError().empty());
    CHECK(node->version == 5);  // the previous generation's map
    CHECK(node->manager.storeFellBack());
    CHECK(std::string(node->manager.warning()).find("upload_sha256 does not match") != std::string::npos);
    refusesReplays(b, *node, 5);
  }
  SECTION("a flipped bit in the newest generation's floors") {
    std::string bytes = readFile(b.store() + ".a");
    const std::size_t at = bytes.find("floor_all ");
    REQUIRE(at != std::string::npos);
    bytes[at + 10] ^= 0x01;
    std::ofstream(b.store() + ".a", std::ios::binary | std::ios::trunc) << bytes;
    std::unique_ptr<TestNode> node = b.restart();
    REQUIRE(node->manager.lastError().empty());
    CHECK(node->version == 5);
    CHECK(node->manager.storeFellBack());
    CHECK(std::string(node->manager.warning()).find("header_sha256") != std::string::npos);
    refusesReplays(b, *node, 5);
  }
  SECTION("the newest generation's file deleted") {
    std::remove((b.store() + ".a").c_str());
    std::unique_ptr<TestNode> node = b.restart();
    REQUIRE(node->manager.lastError().empty());
    CHECK(node->version == 5);
    CHECK(node->manager.storeFellBack());
    refusesReplays(b, *node, 5);
  }
  SECTION("a flipped bit in the previous generation") {
    flipBit(b.store() + ".b", 100);
    std::unique_ptr<TestNode> node = b.restart();
    REQUIRE(node->manager.lastError().empty());
    CHECK(node->version == 6);  // the newest is whole: it is used, and the damage is flagged
    CHECK(node->manager.storeFellBack());
    refusesReplays(b, *node, 6);
  }
  SECTION("an unreadable newest generation (EIO on read)") {
    FaultyStoreSyscalls faults;
    faults.failOn(Op::kRead, EIO, 0, 1);  // the first read is .a's
    TestNode node(b.dir, 16);
    node.config.store_provision_auto = false;
    node.config.store_syscalls = &faults;
    REQUIRE(node.init().ok());
    CHECK(node.version == 5);
    CHECK(node.manager.storeFellBack());
    CHECK(std::string(node.manager.warning()).find("EIO") != std::string::npos);
    refusesReplays(b, node, 5);
  }
  SECTION("both generations damaged: no start, nothing from the initial map") {
    flipBit(b.store() + ".a", 100);
    flipBit(b.store() + ".b", 100);
    std::unique_ptr<TestNode> node = b.restart();
    const std::string error(node->manager.lastError());
    INFO(error);
    CHECK(error.find("no usable generation") != std::string::npos);
    CHECK(error.find("map.store.a") != std::string::npos);
    CHECK(error.find("map.store.b") != std::string::npos);
    CHECK(node->upload(b.second).reason == map_ack_t::REASON_BUSY);
  }
  SECTION("uploads that no longer verify (another key) are never used") {
    auto node = std::make_unique<TestNode>(b.dir, 16);
    node->config.store_provision_auto = false;
    node->config.key_path = writeKeyFile(b.dir, "other.hex", 0x43);
    CHECK_FALSE(node->init().ok());
    CHECK(std::string(node->manager.lastError()).find("does not verify") != std::string::npos);
  }
}

TEST_CASE("a provisioned floor refuses every older sequence and re-provisioning never lowers it",
          "[firmware_map]") {
  const std::string dir = makeTempDir("provision");
  platform::HmacKey key;
  makeKey(0x42, &key);
  node::MapStore store;
  store.init(dir + "/map.store", nullptr);
  node::SequenceFloors floors;
  floors.raiseAll(5000);
  std::string error;
  REQUIRE(store.provision(floors, false, nullptr, &error).ok());
  {
    TestNode node(dir, 16);
    node.config.store_provision_auto = false;
    REQUIRE(node.init().ok());
    CHECK_FALSE(node.manager.storeFellBack());
    CHECK(node.upload(nextUpload(key, 5000, 1)).reason == map_ack_t::REASON_STALE_SEQUENCE);
    CHECK(node.upload(nextUpload(key, 6000, 1)).accepted);
  }
  // Provisioning again is refused without --force; with it, the floors it can read are kept.
  CHECK(store.provision(node::SequenceFloors{}, false, nullptr, &error).code == StatusCode::kInvalidArgument);
  CHECK(error.find("already provisioned") != std::string::npos);
  node::SequenceFloors written;
  REQUIRE(store.provision(node::SequenceFloors{}, true, &written, &error).ok());
  CHECK(written.floorOf(1) == 6000);
  TestNode node(dir, 16);
  node.config.store_provision_auto = false;
  REQUIRE(node.init().ok());
  CHECK(node.version == 0);  // an empty store again
  CHECK(node.upload(nextUpload(key, 6000, 1)).reason == map_ack_t::REASON_STALE_SEQUENCE);
  CHECK(node.upload(nextUpload(key, 6001, 1)).accepted);
}
