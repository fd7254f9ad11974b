// SPDX-License-Identifier: Apache-2.0
// A signed map upload sent over LCM to the running node (sim backend, private network namespace) is
// acknowledged as accepted, and the poses that follow carry the new map version; a bad signature is refused.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include <lcm/lcm.h>

#include "firmware/node/node_app.hpp"
#include "firmware/node/node_config.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "support/private_network.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {

struct Seen {
  std::atomic<int> acks{0}, accepted{0}, refused_signature{0};
  std::atomic<int> last_ack_version{-1};
  std::atomic<int> pose_map_version{-1};
};

void onAck(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* seen = static_cast<Seen*>(user);
  map_ack_t ack{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (!platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 12, &ack).ok()) return;
  if (ack.accepted) ++seen->accepted;
  if (ack.reason == map_ack_t::REASON_BAD_SIGNATURE) ++seen->refused_signature;
  seen->last_ack_version = ack.active_version;
  ++seen->acks;
}

void onPose(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  pose_t m{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 16, &m).ok()) {
    static_cast<Seen*>(user)->pose_map_version = m.map_version;
  }
}

template <typename Pred>
bool waitFor(NodeApp* app, Pred pred) {
  for (int k = 0; k < 20'000 && !pred(); ++k) {
    app->tick(platform::monotonicNs());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

}  // namespace

TEST_CASE("a signed upload over LCM is accepted and swapped in", "[firmware_node][upload]") {
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  const std::string dir = test::makeTempDir("node_upload");
  const std::string key_path = test::writeKeyFile(dir, "key.hex", 0x42);
  const std::string text =
      "camera:\n  backend: sim\n  sim: {paced: false, prerender_frames: 8}\n"
      "map: {store: " +
      dir + "/map.store, store_provision: auto, key: " + key_path +
      ", max_markers: 64}\n"
      "lcm: {url: \"udpm://239.255.76.67:7667?ttl=0\", prefix: UPTEST}\n";
  NodeConfig config;
  const fidpose::ParseError parsed = parseNodeConfig(text, "", &config);
  INFO(parsed.message);
  REQUIRE(parsed.ok());

  lcm_t* lcm = lcm_create(config.lcm.url.c_str());
  REQUIRE(lcm != nullptr);
  Seen seen;
  lcm_subscribe(lcm, "UPTEST_FIDPOSE_MAP_ACK", onAck, &seen);
  lcm_subscribe(lcm, "UPTEST_FIDPOSE_POSE", onPose, &seen);
  std::atomic<bool> stop_rx{false};
  std::thread rx([&] {
    while (!stop_rx) lcm_handle_timeout(lcm, 10);
  });

  NodeApp app;
  std::string error;
  REQUIRE(app.init(config, 0, &error));
  std::string warnings;
  REQUIRE(app.start(&warnings, &error));
  CHECK(waitFor(&app, [&] { return seen.pose_map_version.load() == 0; }));

  platform::HmacKey key;
  test::makeKey(0x42, &key);
  const map_upload_t upload = test::makeUpload(12, 0, 5, 7);
  const std::vector<std::uint8_t> unsigned_bytes = test::encodeUnsigned(upload);
  lcm_publish(lcm, "UPTEST_FIDPOSE_MAP_UPLOAD", unsigned_bytes.data(),
              static_cast<unsigned>(unsigned_bytes.size()));
  CHECK(waitFor(&app, [&] { return seen.acks.load() == 1; }));
  CHECK(seen.refused_signature == 1);
  CHECK(seen.last_ack_version == 0);

  const std::vector<std::uint8_t> bytes = test::signUpload(upload, key);
  lcm_publish(lcm, "UPTEST_FIDPOSE_MAP_UPLOAD", bytes.data(), static_cast<unsigned>(bytes.size()));
  CHECK(waitFor(&app, [&] { return seen.acks.load() == 2; }));
  CHECK(seen.accepted == 1);
  CHECK(seen.last_ack_version == 7);
  // The frame path swaps the map in at the next frame boundary.
  CHECK(waitFor(&app, [&] { return seen.pose_map_version.load() == 7; }));
  CHECK(app.stats().map_version.load() == 7);
  CHECK(app.stats().map_markers.load() == 12);
  CHECK(app.stats().map_uploads_accepted.load() == 1);
  CHECK(app.stats().map_uploads_rejected.load() == 1);

  app.stop();
  stop_rx = true;
  rx.join();
  lcm_destroy(lcm);
}
