// SPDX-License-Identifier: Apache-2.0
// Map upload protocol v2 against the real fidpose-node and the real `fidpose map upload`, each test in a
// private network namespace: a forged ack with no node running, an upload for one node refused by
// another that shares the key, a key rotation with a sequence per key and the old key revoked, the same
// refusal for an unknown key id and a wrong signature, key files refused for their permissions or owner,
// a key read as a systemd credential, and the shipped example configs started as they are.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "fidpose/image_t.hpp"
#include "node_harness.hpp"
#include "platform/crypto/hmac_sha256.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "scenario/scenario_renderer.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"
#include "tools/common/pipeline/scene_output.hpp"
#include "upload_fixture.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::vector<std::string> uploadArgs(const fs::path& key, int version, long long seq,
                                    std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"--key", key.string(),        "--map-version", std::to_string(version),
                                   "--seq", std::to_string(seq), "--timeout",     "3"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_CASE("with no node running, forged acks are ignored and the tool times out", "[node][protocol]") {
  // The defect this protocol fixes: another process on the group answered "accepted" and the tool exited 0.
  const fs::path dir = nodeScratchDir("forged_ack");
  const fs::path scene = writeFastScene(dir);
  const fs::path key = writeKeyFile(dir.string(), "map.key", 0x42);
  const fs::path map = writeMap(dir, scene, 7);
  NodeListener forger;
  std::size_t answered = 0;
  platform::HmacKey guessed;
  makeKey(0x11, &guessed);
  const auto forge = [&] {
    for (; answered < forger.uploads.size(); ++answered) {
      const std::vector<std::uint8_t>& upload = forger.uploads[answered];
      platform::MapUploadHeader header;
      if (!platform::readMapUploadHeader(upload, &header)) continue;
      for (int signed_ack = 0; signed_ack < 2; ++signed_ack) {
        // Everything a forger can copy: the sequence, the version, the node id and the upload's digest.
        map_ack_t ack{};
        REQUIRE(forgedAcceptedAck(upload, &ack));
        if (signed_ack == 1) REQUIRE(platform::signMapAck(guessed, header.key_id, &ack).ok());
        std::vector<std::uint8_t> bytes(platform::MessageRules<map_ack_t>::encodedSize());
        REQUIRE(platform::encodeInto(ack, bytes).ok());
        forger.publish(forger.channels().map_ack, bytes);
      }
    }
  };
  const UploadRun run = uploadWith(dir, map, uploadArgs(key, 7, 100, {"--timeout", "2"}), &forger, forge);
  INFO(run.output);
  CHECK(answered == 1);
  CHECK(run.rc == 4);
  CHECK(contains(run.output, "ignored an unauthenticated ack (unsigned; it says: accepted"));
  CHECK(contains(run.output, "ignored an unauthenticated ack (signature does not verify"));
  CHECK_FALSE(contains(run.output, "accepted: map version"));
}

TEST_CASE("an upload for node A is refused by node B that shares the key", "[node][protocol]") {
  const fs::path dir = nodeScratchDir("wrong_node");
  const fs::path scene = writeFastScene(dir);
  const fs::path key = writeKeyFile(dir.string(), "map.key", 0x42);
  const fs::path map = writeMap(dir, scene, 2);
  NodeListener listener;
  NodeProcess node_b(dir, simNodeConfig(dir, scene, ", node_id: 2"));
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 60s));
  CHECK(listener.health.back().node_id == 2);
  CHECK(listener.health.back().map_keys_loaded == 1);

  const UploadRun for_a = uploadWith(dir, map, uploadArgs(key, 2, 10), &listener);  // --node 1 (default)
  INFO(for_a.output << "\nnode: " << node_b.log());
  CHECK(for_a.rc == 4);
  CHECK(contains(for_a.output,
                 "ignored an unauthenticated ack (from node 2, not node 1; it says: refused, "
                 "wrong node: signed for node 1, this is node 2"));
  REQUIRE(!listener.acks.empty());
  CHECK(listener.acks.back().reason == map_ack_t::REASON_WRONG_NODE);
  CHECK(listener.acks.back().active_version != 2);
  // The same map made for node 2 is taken.
  const UploadRun for_b = uploadWith(dir, map, uploadArgs(key, 2, 11, {"--node", "2"}), &listener);
  INFO(for_b.output);
  CHECK(for_b.rc == 0);
  CHECK(node_b.stop() == 0);
}

TEST_CASE("an unknown key id and a wrong signature get the same refusal", "[node][protocol]") {
  const fs::path dir = nodeScratchDir("probe");
  const fs::path scene = writeFastScene(dir);
  const fs::path key = writeKeyFile(dir.string(), "map.key", 0x42);
  const fs::path wrong = writeKeyFile(dir.string(), "wrong.key", 0x43);
  const fs::path map = writeMap(dir, scene, 2);
  NodeListener listener;
  NodeProcess node(dir, simNodeConfig(dir, scene));
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 60s));
  listener.acks.clear();
  const UploadRun unknown_id = uploadWith(dir, map, uploadArgs(key, 2, 10, {"--key-id", "9"}), &listener);
  const UploadRun wrong_key = uploadWith(dir, map, uploadArgs(wrong, 2, 11), &listener);
  INFO(unknown_id.output << "\n" << wrong_key.output << "\nnode: " << node.log());
  CHECK(unknown_id.rc == 4);
  CHECK(wrong_key.rc == 4);
  const std::string says = "(unsigned; it says: refused, bad signature: signature does not verify)";
  CHECK(contains(unknown_id.output, says));
  CHECK(contains(wrong_key.output, says));
  REQUIRE(listener.acks.size() == 2);
  CHECK(listener.acks[0].reason == listener.acks[1].reason);
  CHECK(platform::mapAckReasonText(listener.acks[0]) == platform::mapAckReasonText(listener.acks[1]));
  CHECK(listener.acks[0].key_id == 0);
  CHECK(listener.acks[1].key_id == 0);
  REQUIRE(listener.waitFor(
      [&] { return !listener.health.empty() && listener.health.back().map_uploads_rejected >= 2; }, 5s));
  CHECK(node.stop() == 0);
}

TEST_CASE("keys rotate: the next key with its own sequence, then the old key revoked", "[node][protocol]") {
  const fs::path dir = nodeScratchDir("rotation");
  const fs::path scene = writeFastScene(dir);
  const fs::path current = writeKeyFile(dir.string(), "map.key", 0x42);
  const fs::path next = writeKeyFile(dir.string(), "next.key", 0x77);
  NodeListener listener;
  {
    NodeProcess node(dir, simNodeConfig(dir, scene, ", next_key: \"" + next.string() + "\", next_key_id: 2"));
    REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 60s));
    CHECK(listener.health.back().map_keys_loaded == 2);
    const UploadRun a = uploadWith(dir, writeMap(dir, scene, 2), uploadArgs(current, 2, 1000), &listener);
    // The next key's sequence is its own: 5 is below the current key's 1000 and is taken.
    const UploadRun b =
        uploadWith(dir, writeMap(dir, scene, 3), uploadArgs(next, 3, 5, {"--key-id", "2"}), &listener);
    // A replay under the next key is refused (a signed refusal: exit 3).
    const UploadRun c =
        uploadWith(dir, writeMap(dir, scene, 4), uploadArgs(next, 4, 5, {"--key-id", "2"}), &listener);
    INFO(a.output << "\n" << b.output << "\n" << c.output << "\nnode: " << node.log());
    CHECK(a.rc == 0);
    CHECK(b.rc == 0);
    CHECK(c.rc == 3);
    CHECK(contains(c.output, "stale sequence"));
    CHECK(node.stop() == 0);
  }
  // The old key revoked: the next key becomes the only one.
  listener.health.clear();
  std::string config = simNodeConfig(dir, scene, ", key_id: 2");
  const std::string old_key = "key: \"" + current.string() + "\"";
  config.replace(config.find(old_key), old_key.size(), "key: \"" + next.string() + "\"");
  NodeProcess node(dir, config);
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 60s));
  CHECK(listener.health.back().map_keys_loaded == 1);
  const UploadRun old =
      uploadWith(dir, writeMap(dir, scene, 5), uploadArgs(current, 5, 2000, {"--timeout", "2"}), &listener);
  const UploadRun kept =
      uploadWith(dir, writeMap(dir, scene, 6), uploadArgs(next, 6, 6, {"--key-id", "2"}), &listener);
  INFO(old.output << "\n" << kept.output << "\nnode: " << node.log());
  CHECK(old.rc == 4);
  CHECK(contains(old.output, "bad signature"));
  CHECK(kept.rc == 0);
  CHECK(node.stop() == 0);
}

TEST_CASE("an upload flood is answered at the ack rate, the excess dropped and counted", "[node][protocol]") {
  const fs::path dir = nodeScratchDir("flood");
  const fs::path scene = writeFastScene(dir);
  const fs::path key = writeKeyFile(dir.string(), "map.key", 0x42);
  NodeListener listener;
  NodeProcess node(dir, simNodeConfig(dir, scene, ", max_acks_per_s: 10"));
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 60s));
  // Junk behind a map_upload_t fingerprint: cheap to refuse, and each refusal would be an ack but for the
  // rate.
  const std::vector<std::uint8_t> junk = fingerprintedJunkUpload();
  listener.acks.clear();
  constexpr int kSent = 200;
  const auto start = std::chrono::steady_clock::now();
  // About a millisecond apart: LCM's own upload queue (2 messages) then rarely overflows, so that the node
  // sees, and counts, what its ack rate drops (what LCM drops in a burst it never sees). The acks wait in
  // the listener's socket meanwhile (its waitFor may block for a while when nothing arrives).
  for (int i = 0; i < kSent; ++i) {
    listener.publish(listener.channels().map_upload, junk);
    std::this_thread::sleep_for(1ms);
  }
  listener.waitFor([] { return false; }, 1500ms);
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(listener.acks.size() << " acks in " << elapsed_s << " s\nnode: " << node.log());
  // At most the bucket (10) plus 10 a second, and a margin for the time the last ack took to arrive.
  CHECK(listener.acks.size() >= 5);
  CHECK(static_cast<double>(listener.acks.size()) <= 10.0 + 10.0 * elapsed_s + 2.0);
  const auto dropped = [&] {
    return listener.health.empty() ? 0 : listener.health.back().map_uploads_dropped;
  };
  REQUIRE(listener.waitFor([&] { return dropped() >= 50; }, 5s));
  CHECK(dropped() + static_cast<std::int64_t>(listener.acks.size()) <= kSent);
  // Once the flood is over the node answers again: a valid upload is taken.
  listener.waitFor([] { return false; }, 1000ms);
  const UploadRun run = uploadWith(dir, writeMap(dir, scene, 2), uploadArgs(key, 2, 10), &listener);
  INFO(run.output);
  CHECK(run.rc == 0);
  CHECK(node.stop() == 0);
}

TEST_CASE("a key file open to others or owned by another user stops the node at start", "[node][protocol]") {
  const fs::path dir = nodeScratchDir("key_mode");
  const fs::path scene = writeFastScene(dir);
  const fs::path key = writeKeyFile(dir.string(), "map.key", 0x42);
  SECTION("mode 0644") {
    REQUIRE(::chmod(key.c_str(), 0644) == 0);
    NodeProcess node(dir, simNodeConfig(dir, scene));
    CHECK(node.stop(10000ms, SIGCONT) == 1);
    INFO(node.log());
    CHECK(contains(node.log(),
                   "fidpose-node: map.key: key file '" + key.string() + "': permissions 0644 are too open"));
  }
  SECTION("another owner") {
    REQUIRE(::chown(key.c_str(), 4242, static_cast<gid_t>(-1)) == 0);
    NodeProcess node(dir, simNodeConfig(dir, scene));
    CHECK(node.stop(10000ms, SIGCONT) == 1);
    INFO(node.log());
    CHECK(contains(node.log(), "owned by uid 4242"));
  }
}

TEST_CASE("a key read as a systemd credential, root-owned and 0600", "[node][protocol]") {
  // What LoadCredential= gives the service: $CREDENTIALS_DIRECTORY holding a copy of the key. (The
  // DynamicUser= part, systemd giving that copy to the service's user, needs systemd and is not run here.)
  const fs::path dir = nodeScratchDir("credential");
  const fs::path scene = writeFastScene(dir);
  fs::create_directories(dir / "credentials");
  writeKeyFile((dir / "credentials").string(), "map-key", 0x42);
  const fs::path key = writeKeyFile(dir.string(), "map.key", 0x42);  // the sender's copy
  std::string config = simNodeConfig(dir, scene);
  const std::string path_key = "key: \"" + key.string() + "\"";
  config.replace(config.find(path_key), path_key.size(), "key: credential:map-key");
  ::setenv("CREDENTIALS_DIRECTORY", (dir / "credentials").c_str(), 1);
  NodeListener listener;
  NodeProcess node(dir, config);
  ::unsetenv("CREDENTIALS_DIRECTORY");
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 60s));
  const UploadRun run = uploadWith(dir, writeMap(dir, scene, 2), uploadArgs(key, 2, 10), &listener);
  INFO(run.output << "\nnode: " << node.log());
  CHECK(run.rc == 0);
  CHECK(node.stop() == 0);
}

}  // namespace
}  // namespace fidpose::test
