// SPDX-License-Identifier: Apache-2.0
// The shipped example configs (firmware/config/) started as they are by the real fidpose-node: node-sim.yaml
// and node-lcm.yaml run and process frames, with `key: ""` reading no key and refusing (and counting) an
// upload; node-v4l2.yaml and node-libcamera.yaml need a camera this machine lacks: here they are checked
// (--check-config), and node-v4l2.yaml runs on a fake V4L2 kernel in tests/unit/firmware/node.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <regex>

#include "fidpose/image_t.hpp"
#include "node_harness.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "scenario/scenario_renderer.hpp"
#include "support/test_paths.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"
#include "upload_fixture.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kConfigDir = fidpose::test::sourceDir() / "firmware/config";

/// The shipped file's text.
std::string shipped(const std::string& name) { return readText(kConfigDir / name); }

/// Sends one signed upload (a key the node does not hold: it has none) and checks the unsigned refusal.
void uploadRefused(NodeListener* listener) {
  platform::HmacKey key;
  makeKey(0x42, &key);
  listener->acks.clear();
  for (int attempt = 0; attempt < 3 && listener->acks.empty(); ++attempt) {
    listener->publish(listener->channels().map_upload, signUpload(makeUpload(3, 0, 10, 2), key));
    listener->waitFor([&] { return !listener->acks.empty(); }, 5s);
  }
  REQUIRE_FALSE(listener->acks.empty());
  CHECK_FALSE(listener->acks.back().accepted);
  CHECK(listener->acks.back().reason == map_ack_t::REASON_BAD_SIGNATURE);
  CHECK(listener->acks.back().key_id == 0);
  REQUIRE(listener->waitFor(
      [&] { return !listener->health.empty() && listener->health.back().map_uploads_rejected >= 1; }, 5s));
  CHECK(listener->health.back().map_keys_loaded == 0);
}

TEST_CASE("the shipped node-sim.yaml starts as it is, tracks, and refuses uploads", "[node][examples]") {
  const fs::path dir = nodeScratchDir("example_sim");
  NodeListener listener;
  NodeProcess node(dir, shipped("node-sim.yaml"));
  const bool got =
      listener.waitFor([&] { return countOk(listener.poses) >= 5 && !listener.health.empty(); }, 120s);
  INFO(node.log());
  REQUIRE(got);
  CHECK(node.log().find("warning: map.key is empty: no key is read, map uploads are refused") !=
        std::string::npos);
  uploadRefused(&listener);
  CHECK(node.stop() == 0);
}

TEST_CASE("the shipped node-lcm.yaml starts as it is with its camera.yaml and map.yaml", "[node][examples]") {
  // The config beside its calibration and map, as shipped (relative paths resolve against its folder).
  const fs::path dir = nodeScratchDir("example_lcm");
  for (const char* name : {"camera.yaml", "map.yaml"}) fs::copy_file(kConfigDir / name, dir / name);
  NodeListener listener;
  NodeProcess node(dir, shipped("node-lcm.yaml"));
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 30s));
  // A few small bench frames (a grey gradient: nothing to track, but each is processed and published).
  image_t image{};
  image.width = 320;
  image.height = 240;
  image.stride = 320;
  image.pixel_format = image_t::FORMAT_GRAY8;
  image.scale = 1;
  image.num_bytes = 320 * 240;
  image.data.resize(320 * 240);
  for (int i = 0; i < 320 * 240; ++i)
    image.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i % 251);
  std::vector<std::uint8_t> wire(320 * 240 + 1024);
  for (int k = 0; k < 10; ++k) {
    image.frame_seq = k;
    image.utime = 1'000'000 + k * 100'000;
    const platform::EncodeResult r = platform::encodeInto(image, std::span<std::uint8_t>(wire));
    REQUIRE(r.ok());
    listener.publish("FIDPOSE_IMAGE", std::vector<std::uint8_t>(wire.begin(), wire.begin() + r.size));
    listener.waitFor([] { return false; }, 100ms);
  }
  CHECK(listener.waitFor([&] { return listener.poses.size() >= 5; }, 10s));
  INFO(node.log());
  CHECK(node.log().find("map version 1 (4 markers)") != std::string::npos);
  uploadRefused(&listener);
  CHECK(node.stop() == 0);
}

TEST_CASE("the shipped node-v4l2.yaml and node-libcamera.yaml pass --check-config", "[node][examples]") {
  // No camera here: the libcamera one is only checked (this build may not even have the backend; see
  // tests/unit/firmware/node for node-v4l2.yaml running on a fake V4L2 kernel).
  // --check-config reads the files each names: the v4l2 and libcamera ones read their key as systemd's
  // credential map-key, given here as the service would have it.
  const fs::path dir = nodeScratchDir("example_check");
  fs::create_directories(dir / "credentials");
  writeKey(dir / "credentials" / "map-key");
  REQUIRE(::setenv("CREDENTIALS_DIRECTORY", (dir / "credentials").c_str(), 1) == 0);
  for (const char* name : {"node-v4l2.yaml", "node-libcamera.yaml", "node-sim.yaml", "node-lcm.yaml"}) {
    INFO(name);
    CHECK(runProgram({nodeBinary(), "--config", (kConfigDir / name).string(), "--check-config"},
                     dir / "check.log") == 0);
    INFO(readText(dir / "check.log"));
    CHECK(readText(dir / "check.log").find("is valid") != std::string::npos);
  }
  ::unsetenv("CREDENTIALS_DIRECTORY");
  WARN("node-libcamera.yaml: no libcamera camera on this machine: checked only, not run");
}

}  // namespace
}  // namespace fidpose::test
