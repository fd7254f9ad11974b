// SPDX-License-Identifier: Apache-2.0
// The real fidpose-node and its map store, each test in a private network namespace: the node killed with
// SIGKILL during uploads restarts with the map it acked (or the one in flight) and refuses the replay; a
// store lost under a running node refuses uploads while poses go on, and a restart is refused until the
// store is provisioned again, after which the captured upload is a replay.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <random>
#include <thread>

#include "firmware/map/upload_map.hpp"
#include "node_harness.hpp"
#include "platform/store/atomic_file.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"
#include "tools/common/pipeline/scene_output.hpp"
#include "upload_fixture.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

TEST_CASE("a lost store refuses uploads while the node tracks, and no restart replays", "[node][store]") {
  // The store lives in its own folder, which vanishes under the running node (a lost disk): the next upload
  // is refused with STORAGE_FAILED while poses go on with the map in use (uploads run on the receive thread;
  // the frame path only takes a map already persisted). A restart is refused until the store is provisioned
  // again; with a floor at the last sequence, the captured upload is refused as a replay.
  const fs::path dir = nodeScratchDir("store_lost");
  const fs::path scene = writeFastScene(dir);
  writeKey(dir / "map.key");
  std::string config = simNodeConfig(dir, scene, "", "off");
  const std::string store = (dir / "map.store").string();
  config.replace(config.find(store), store.size(), (dir / "state" / "map.store").string());
  std::ofstream(dir / "node.yaml") << config;
  const std::string node_yaml = (dir / "node.yaml").string();
  REQUIRE(runProgram({nodeBinary(), "--config", node_yaml, "--provision", "--seq-floor", "0"},
                     dir / "provision.log") == 0);
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene.string());
  const fs::path map = dir / "mockup.map.yaml";
  std::ofstream(map) << tools::targetMapText(truth.scene()->targets[0]);
  const auto upload = [&](const char* version, const char* seq) {
    return runProgram({FIDPOSE_CLI_BINARY, "map", "upload", map.string(), "--key", (dir / "map.key").string(),
                       "--url", kTestLcmUrl, "--map-version", version, "--seq", seq, "--timeout", "10"},
                      dir / "upload.log");
  };
  NodeListener listener;
  std::vector<std::uint8_t> accepted_bytes;
  {
    NodeProcess node(dir, config);
    REQUIRE(listener.waitFor([&] { return countOk(listener.poses) >= 3; }, 90s));
    INFO(node.log());
    REQUIRE(upload("2", "10") == 0);
    REQUIRE(listener.waitFor([&] { return !listener.acks.empty() && !listener.uploads.empty(); }, 10s));
    REQUIRE(listener.acks.back().accepted);
    accepted_bytes = listener.uploads.back();

    fs::remove_all(dir / "state");
    listener.acks.clear();
    CHECK(upload("3", "11") != 0);
    REQUIRE(listener.waitFor([&] { return !listener.acks.empty(); }, 10s));
    const fidpose::map_ack_t ack = listener.acks.back();
    CHECK(ack.reason == fidpose::map_ack_t::REASON_STORAGE_FAILED);
    CHECK(ack.active_version == 2);
    const std::string text(reinterpret_cast<const char*>(ack.reason_text));
    INFO(text);
    CHECK(text.find("ENOENT") != std::string::npos);
    // The ack names the file; the node's log has its whole path.
    CHECK(text.find("('map.store.") != std::string::npos);
    CHECK(node.log().find("fidpose-node: upload refused: map store: creating '" + (dir / "state").string() +
                          "/map.store.") != std::string::npos);
    listener.poses.clear();
    REQUIRE(listener.waitFor([&] { return countOk(listener.poses) >= 5; }, 30s));
    CHECK(listener.poses.back().map_version == 2);
    listener.health.clear();
    REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 5s));
    CHECK(listener.health.back().map_store_in_doubt == 0);
    CHECK(node.stop() == 0);
  }
  CHECK(runProgram({nodeBinary(), "--config", node_yaml, "--frames", "1"}, dir / "refused.log") == 1);
  CHECK(readFile((dir / "refused.log").string()).find("provision it again") != std::string::npos);
  REQUIRE(runProgram({nodeBinary(), "--config", node_yaml, "--provision", "--seq-floor", "10"},
                     dir / "provision.log") == 0);
  listener.waitFor([] { return false; }, 300ms);  // what the stopped node sent is still queued: drained
  listener.poses.clear();
  NodeProcess node(dir, config);
  REQUIRE(listener.waitFor([&] { return countOk(listener.poses) >= 1; }, 90s));
  CHECK(listener.poses.back().map_version != 2);  // an empty store: map.initial again
  listener.acks.clear();
  for (int attempt = 0; attempt < 3 && listener.acks.empty(); ++attempt) {
    listener.publish(listener.channels().map_upload, accepted_bytes);
    listener.waitFor([&] { return !listener.acks.empty(); }, 5s);
  }
  REQUIRE_FALSE(listener.acks.empty());
  CHECK(listener.acks.back().reason == fidpose::map_ack_t::REASON_STALE_SEQUENCE);
  CHECK(node.stop() == 0);
}

TEST_CASE("the node killed with SIGKILL during uploads restarts with the map it last acked or the next",
          "[node][crash]") {
  // Uploads of 300 markers alternating two maps (sender_seq n, version 1000 + n), each sent once the
  // previous one is acked. A watcher kills the node at a random moment or, every other life, the moment
  // the store's temporary file appears (inside the write). After each kill the store holds the map of the
  // last acked upload or of the one in flight, whole; the restarted node reports that map's version in its
  // first health message and refuses that upload again as a replay. The lives go on (up to a bound) until
  // three kills have landed inside a write. The store is provisioned with fidpose-node --provision, and
  // before that the node refuses to start.
  const fs::path dir = nodeScratchDir("crash");
  const fs::path scene = writeFastScene(dir);
  writeKeyFile(dir.string(), "map.key", 0x42);
  platform::HmacKey key;
  makeKey(0x42, &key);
  // Uploads follow each other as fast as the node acks them: the ack rate limit out of the way.
  std::string config = simNodeConfig(dir, scene, ", max_acks_per_s: 1000", "off");
  const std::string period = "health_period_s: 1.0";
  config.replace(config.find(period), period.size(), "health_period_s: 0.2");
  const std::string store = (dir / "map.store").string();
  const std::string temporary_a = platform::temporaryPathFor(store + ".a");
  const std::string temporary_b = platform::temporaryPathFor(store + ".b");
  const auto writing = [&] {
    struct stat info {};
    return ::stat(temporary_a.c_str(), &info) == 0 || ::stat(temporary_b.c_str(), &info) == 0;
  };
  {
    std::ofstream(dir / "node.yaml") << config;
    const std::string node_yaml = (dir / "node.yaml").string();
    CHECK(runProgram({nodeBinary(), "--config", node_yaml, "--frames", "1"}, dir / "refused.log") == 1);
    INFO(readFile((dir / "refused.log").string()));
    CHECK(readFile((dir / "refused.log").string()).find("is not provisioned") != std::string::npos);
    REQUIRE(runProgram({nodeBinary(), "--config", node_yaml, "--provision", "--seq-floor", "0"},
                       dir / "provision.log") == 0);
  }
  constexpr int kMarkers = 300;
  const auto versionOf = [](std::int64_t seq) { return static_cast<std::int32_t>(1000 + seq); };
  const auto uploadOf = [&](std::int64_t seq) {
    return signUpload(makeUpload(kMarkers, static_cast<int>(seq % 2), seq, versionOf(seq)), key);
  };

  NodeListener listener;
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<int> delay_ms(0, 400);
  std::int64_t acked = 0;      // the store's sequence as last verified, then every accepted upload's
  std::int64_t floor = 0;      // the store's replay floor as last verified
  std::int64_t in_flight = 0;  // the sequence last sent
  int lives = 0;
  int kills_during_write = 0;
  int uploads_accepted = 0;
  for (int life = 0; life < 40 && (life < 10 || kills_during_write < 3); ++life) {
    ++lives;
    listener.health.clear();
    listener.acks.clear();
    NodeProcess node(dir, config);
    REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 30s));
    INFO("life " << life << "\n" << node.log());
    if (acked > 0) {
      // It runs the map the store holds, and the store's sequence came back with it.
      CHECK(listener.health.front().map_version == versionOf(acked));
      listener.acks.clear();
      listener.publish(listener.channels().map_upload, uploadOf(acked));
      REQUIRE(listener.waitFor([&] { return !listener.acks.empty(); }, 10s));
      CHECK(listener.acks.back().reason == fidpose::map_ack_t::REASON_STALE_SEQUENCE);
      CHECK(listener.acks.back().active_version == versionOf(acked));
    }
    // The kill the last life left inside a write has been met by this start; the file goes now so that
    // this life's kill is aimed, and counted, by a file of its own.
    ::unlink(temporary_a.c_str());
    ::unlink(temporary_b.c_str());

    const bool aimed = life % 2 == 1;
    const int wait_ms = aimed ? delay_ms(rng) / 4 : delay_ms(rng);
    std::atomic<bool> killed{false};
    std::thread watcher([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
      if (aimed) {
        const auto end = std::chrono::steady_clock::now() + 10s;
        while (std::chrono::steady_clock::now() < end && !writing()) {}
      }
      ::kill(node.pid(), SIGKILL);
      killed = true;
    });
    while (!killed) {
      // Above the floor, which a kill between the floor's write and the map's leaves one above `acked`.
      const std::int64_t seq = std::max(acked, floor) + 1;
      in_flight = seq;
      listener.acks.clear();
      listener.publish(listener.channels().map_upload, uploadOf(seq));
      if (!listener.waitFor([&] { return killed || !listener.acks.empty(); }, 5s) || listener.acks.empty())
        continue;
      const fidpose::map_ack_t& ack = listener.acks.back();
      if (ack.reason == fidpose::map_ack_t::REASON_BUSY) continue;
      CHECK(ack.accepted);
      CHECK(ack.sender_seq == seq);
      if (!ack.accepted) break;
      acked = seq;
      ++uploads_accepted;
    }
    watcher.join();
    CHECK(node.kill() == 128 + SIGKILL);
    if (writing()) ++kills_during_write;
    listener.waitFor([] { return false; }, 100ms);  // what the killed node had sent

    // The store: the last acked map or the one in flight, whole, and a floor no lower than either.
    const StoredState stored = loadStoredState(store);
    REQUIRE(stored.found);
    const std::int64_t seq = stored.upload_seq;
    CHECK(stored.floor >= std::max(seq, floor));
    CHECK(stored.floor <= std::max(in_flight, floor));
    floor = stored.floor;
    if (seq == 0) {
      CHECK(acked == 0);
      continue;
    }
    CHECK((seq == acked || seq == in_flight));
    MarkerMap expected;
    REQUIRE(expected.init(1024).ok());
    REQUIRE(node::markerMapFromUpload(makeUpload(kMarkers, static_cast<int>(seq % 2), seq, versionOf(seq)),
                                      &expected)
                .accepted());
    CHECK(stored.map == expected);
    acked = seq;
  }
  INFO("lives " << lives << ", kills inside a write " << kills_during_write << ", uploads accepted "
                << uploads_accepted << ", last sequence " << acked);
  CHECK(kills_during_write >= 3);
  CHECK(acked >= 10);
  NodeProcess last(dir, config);
  listener.health.clear();
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 30s));
  CHECK(listener.health.front().map_version == versionOf(acked));
  CHECK(last.stop() == 0);
}

}  // namespace
}  // namespace fidpose::test
