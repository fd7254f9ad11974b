// SPDX-License-Identifier: Apache-2.0
// The whole node on the sim backend (prerendered frames of the built-in scene) inside a private network
// namespace: poses, detections and health are published and decode, the target is tracked, and after
// start the frame path makes no heap allocation over 10 000 frames.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include <lcm/lcm.h>

#include "firmware/node/node_app.hpp"
#include "firmware/node/node_config.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "support/alloc_counter.hpp"
#include "support/private_network.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {

NodeConfig simConfig(const char* prefix, int prerender) {
  const std::string text =
      std::string("camera:\n  backend: sim\n  sim: {paced: false, prerender_frames: ") +
      std::to_string(prerender) +
      "}\nmap: {store: /tmp/fidpose-test-node/map.store, store_provision: auto, key: \"\"}\n"
      "lcm: {url: \"udpm://239.255.76.67:7667?ttl=0\", prefix: " +
      prefix + "}\npipeline: {health_period_s: 0.1}\n";
  NodeConfig config;
  const fidpose::ParseError parsed = parseNodeConfig(text, "", &config);
  INFO(parsed.message);
  REQUIRE(parsed.ok());
  return config;
}

struct Received {
  std::atomic<int> poses{0}, ok{0}, detections{0}, health{0}, bad{0};
};

void onPose(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* r = static_cast<Received*>(user);
  pose_t m{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (!platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 16, &m).ok()) {
    ++r->bad;
    return;
  }
  ++r->poses;
  if (m.status == pose_t::STATUS_OK && m.points_used >= 8 && m.q_C_T_wxyz[0] >= 0.0 && m.cov_C_T[0] > 0.0 &&
      m.n_points > 0 && m.dist_bc_m > 0.0) {
    ++r->ok;
  }
}

void onDetections(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* r = static_cast<Received*>(user);
  detections_t m{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (!platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 16, &m).ok())
    ++r->bad;
  else
    ++r->detections;
}

void onHealth(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* r = static_cast<Received*>(user);
  health_t m{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (!platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 16, &m).ok() ||
      m.map_markers <= 0 || m.rss_bytes <= 0) {
    ++r->bad;
    return;
  }
  ++r->health;
}

void runUntilFinished(NodeApp* app) {
  for (int k = 0; k < 600'000 && !app->finished(); ++k) {
    app->tick(platform::monotonicNs());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace

TEST_CASE("the node tracks the sim scene and its messages decode", "[firmware_node][app]") {
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  const NodeConfig config = simConfig("APPTEST", 24);
  lcm_t* rx = lcm_create(config.lcm.url.c_str());
  REQUIRE(rx != nullptr);
  Received received;
  lcm_subscribe(rx, "APPTEST_FIDPOSE_POSE", onPose, &received);
  lcm_subscribe(rx, "APPTEST_FIDPOSE_DETECTIONS", onDetections, &received);
  lcm_subscribe(rx, "APPTEST_FIDPOSE_HEALTH", onHealth, &received);
  std::atomic<bool> stop_rx{false};
  std::thread rx_thread([&] {
    while (!stop_rx) lcm_handle_timeout(rx, 20);
  });

  NodeApp app;
  std::string error;
  REQUIRE(app.init(config, 120, &error));
  std::string warnings;
  REQUIRE(app.start(&warnings, &error));
  runUntilFinished(&app);
  app.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  stop_rx = true;
  rx_thread.join();
  lcm_destroy(rx);

  CHECK(app.finished());
  CHECK(app.stats().frames_processed.load() == 120);
  CHECK(received.bad == 0);
  CHECK(received.poses == 120);
  CHECK(received.detections == 120);
  CHECK(received.health >= 1);
  // The built-in scene keeps the target in view; unpaced, the ring drops frames and the prerendered loop
  // jumps back, so the track is lost now and then (93..120 tracked frames seen): at least half are.
  CHECK(received.ok >= 60);
  CHECK(app.summaryLine(platform::monotonicNs()).rfind("fidpose-node summary: frames 120 ", 0) == 0);
}

TEST_CASE("the node makes no heap allocation per frame over 10000 frames", "[firmware_node][app][alloc]") {
  if (!test::mallocCounted()) {
    // Under AddressSanitizer only operator new is counted and the run takes minutes; the node's frame path
    // runs under the sanitizers in the test above.
    WARN("the sanitizer build counts C++ allocations only: skipped here, the host build runs it in full");
    return;
  }
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  NodeConfig config = simConfig("APPALLOC", 16);
  config.camera.sim.paced = false;
  config.pipeline.thumbnail_period_s = 0.05;  // thumbnails on the frame path too
  NodeApp app;
  std::string error;
  REQUIRE(app.init(config, 10'000, &error));
  std::string warnings;
  REQUIRE(app.start(&warnings, &error));
  // The node's LCM instance subscribes to map uploads (always: with no key it refuses and counts them), so
  // its receive thread hears the group, the node's own thumbnails included, and LCM allocates its fragment
  // buffers on that thread for the first fragmented messages (18 allocations in the first 2 s here, none
  // after). That thread is off the frame path, which may not allocate at all: the count starts once it has
  // warmed up (the frame path from its first frame is counted by test_pipeline and test_node_lcm).
  const auto warm_until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while ((std::chrono::steady_clock::now() < warm_until || app.stats().frames_processed.load() < 200) &&
         !app.finished()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE_FALSE(app.finished());
  std::uint64_t counted = 0;
  {
    const test::AllocationScope scope;
    for (int k = 0; k < 600'000 && !app.finished(); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    counted = scope.count();
  }
  app.stop();
  CHECK(app.stats().frames_processed.load() == 10'000);
  // Unpaced, the ring drops frames and the prerendered loop jumps back: not every frame is tracked.
  CHECK(app.stats().poses_ok.load() > 5'000);
  CHECK(app.publishFailures() == 0);
  CHECK(counted == 0);
}
