// SPDX-License-Identifier: Apache-2.0
// The real fidpose-node end to end, each test in a private network namespace: the sim camera's poses
// against the scene's truth, a signed map upload with `fidpose map upload`, hostile uploads refused while
// the node keeps tracking, and bench frames published on FIDPOSE_IMAGE tracked. The map store's tests
// (SIGKILL during uploads, a lost store) are in test_node_store.cpp.
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <span>

#include "fidpose/image_t.hpp"
#include "metrology/pose_errors.hpp"
#include "node_harness.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "scenario/scenario_renderer.hpp"
#include "tools/common/evaluation/lcm_log_poses.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"
#include "tools/common/pipeline/scene_output.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr double kRadToDeg = 180.0 / M_PI;

// The OK poses' worst errors against the scene's truth.
struct Accuracy {
  int ok = 0;
  double worst_position_mm = 0;
  double worst_rotation_deg = 0;
};

Accuracy accuracy(const std::vector<fidpose::pose_t>& poses, const tools::LoopTruth& truth) {
  Accuracy a;
  for (const fidpose::pose_t& p : poses) {
    if (p.status != fidpose::pose_t::STATUS_OK) continue;
    const int k = truth.sceneFrame(p.frame_seq);
    REQUIRE(k >= 0);
    const PoseErrors e = comparePoses(truth.frame(k).targets[0].T_C_T, tools::poseOf(p));
    ++a.ok;
    a.worst_position_mm = std::max(a.worst_position_mm, 1000.0 * e.position_error_norm_m);
    a.worst_rotation_deg = std::max(a.worst_rotation_deg, kRadToDeg * e.rotation_angle_rad);
  }
  return a;
}

TEST_CASE("the node with the sim camera publishes decodable poses that match the truth", "[node]") {
  const fs::path dir = nodeScratchDir("sim");
  const fs::path scene = writeFastScene(dir);
  writeKey(dir / "map.key");
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene.string());
  NodeListener listener;
  NodeProcess node(dir, simNodeConfig(dir, scene));
  const bool got =
      listener.waitFor([&] { return listener.poses.size() >= 30 && !listener.health.empty(); }, 90s);
  INFO(node.log());
  REQUIRE(got);
  CHECK(listener.refused == 0);
  for (std::size_t i = 1; i < listener.poses.size(); ++i) {
    CHECK(listener.poses[i].frame_seq > listener.poses[i - 1].frame_seq);
  }
  const Accuracy a = accuracy(listener.poses, truth);
  CHECK(a.ok >= 20);
  CHECK(a.worst_position_mm < 10.0);
  CHECK(a.worst_rotation_deg < 1.0);
  CHECK(listener.health.back().frames_processed > 0);
  CHECK(listener.health.back().capture_state == fidpose::health_t::CAPTURE_STREAMING);
  // SIGTERM (systemd's stop) ends it cleanly: exit status 0 and its summary line.
  CHECK(node.stop(5000ms, SIGTERM) == 0);
  CHECK(node.log().find("fidpose-node summary: frames ") != std::string::npos);
}

TEST_CASE("a signed map upload is taken and hostile uploads are refused while the node tracks", "[node]") {
  const fs::path dir = nodeScratchDir("upload");
  const fs::path scene = writeFastScene(dir);
  writeKey(dir / "map.key");
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene.string());
  NodeListener listener;
  NodeProcess node(dir, simNodeConfig(dir, scene));
  REQUIRE(listener.waitFor([&] { return countOk(listener.poses) >= 3; }, 90s));

  // The scene's nominal map as version 2, sent with the upload tool.
  const fs::path map = dir / "mockup.map.yaml";
  std::ofstream(map) << tools::targetMapText(truth.scene()->targets[0]);
  const int rc =
      runProgram({FIDPOSE_CLI_BINARY, "map", "upload", map.string(), "--key", (dir / "map.key").string(),
                  "--url", kTestLcmUrl, "--map-version", "2", "--seq", "10", "--timeout", "10"},
                 dir / "upload.log");
  {
    std::ifstream in(dir / "upload.log");
    std::stringstream s;
    s << in.rdbuf();
    INFO("fidpose map upload: " << s.str() << "\nnode: " << node.log());
    REQUIRE(rc == 0);
  }
  REQUIRE(listener.waitFor([&] { return !listener.acks.empty() && !listener.uploads.empty(); }, 10s));
  CHECK(listener.acks.back().accepted);
  CHECK(listener.acks.back().version == 2);
  CHECK(listener.acks.back().sender_seq == 10);
  listener.poses.clear();
  REQUIRE(listener.waitFor([&] { return countOk(listener.poses) >= 3; }, 30s));
  CHECK(listener.poses.back().map_version == 2);

  const std::vector<std::uint8_t> accepted_bytes = listener.uploads.front();
  const auto refusedWith = [&](const std::vector<std::uint8_t>& bytes) -> std::int8_t {
    // A message of many datagrams can lose one in the namespace's small UDP buffers: up to three tries.
    listener.acks.clear();
    for (int attempt = 0; attempt < 3 && listener.acks.empty(); ++attempt) {
      listener.publish(listener.channels().map_upload, bytes);
      listener.waitFor([&] { return !listener.acks.empty(); }, 5s);
    }
    if (listener.acks.empty()) return -1;
    CHECK_FALSE(listener.acks.back().accepted);
    CHECK(listener.acks.back().active_version == 2);
    return listener.acks.back().reason;
  };
  SECTION("hostile uploads") {
    // Replayed: the accepted upload again, byte for byte.
    CHECK(refusedWith(accepted_bytes) == fidpose::map_ack_t::REASON_STALE_SEQUENCE);
    // Forged: one byte of the markers changed, the signature left as it was.
    std::vector<std::uint8_t> forged = accepted_bytes;
    forged[forged.size() / 2] ^= 0x5a;
    CHECK(refusedWith(forged) == fidpose::map_ack_t::REASON_BAD_SIGNATURE);
    // Oversized: past the node's upload limit (the encoding of map.max_markers = 1024 markers), behind a
    // map_upload_t fingerprint.
    std::vector<std::uint8_t> oversized((1u << 20) + 4096, 0);
    std::copy(accepted_bytes.begin(), accepted_bytes.begin() + 8, oversized.begin());
    CHECK(refusedWith(oversized) == fidpose::map_ack_t::REASON_TOO_LARGE);
    // Malformed: the fingerprint followed by garbage. The node checks the count against the length before
    // the signature, so garbage fails there (a count over MAX_MARKERS reads as too large); any refusal
    // keeps the map.
    std::vector<std::uint8_t> malformed(200);
    std::mt19937 rng(5);
    for (auto& b : malformed) b = static_cast<std::uint8_t>(rng());
    std::copy(accepted_bytes.begin(), accepted_bytes.begin() + 8, malformed.begin());
    const std::int8_t reason = refusedWith(malformed);
    CHECK((reason == fidpose::map_ack_t::REASON_MALFORMED || reason == fidpose::map_ack_t::REASON_TOO_LARGE));
    // Too short to hold a fingerprint and a signature.
    CHECK(refusedWith(std::vector<std::uint8_t>(accepted_bytes.begin(), accepted_bytes.begin() + 12)) ==
          fidpose::map_ack_t::REASON_MALFORMED);
    // Still tracking with the accepted map.
    listener.poses.clear();
    REQUIRE(listener.waitFor([&] { return countOk(listener.poses) >= 5; }, 30s));
    CHECK(listener.poses.back().map_version == 2);
    const Accuracy a = accuracy(listener.poses, truth);
    CHECK(a.worst_position_mm < 10.0);
    REQUIRE(listener.waitFor(
        [&] { return !listener.health.empty() && listener.health.back().map_uploads_rejected >= 5; }, 5s));
  }
  CHECK(node.stop() == 0);
}

TEST_CASE("frames published on the image channel are tracked", "[node]") {
  const fs::path dir = nodeScratchDir("image");
  const fs::path scene = writeFastScene(dir);
  const std::string config = lcmBenchConfig(dir, scene, 2208, 1242, 1.0);
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene.string());
  const SceneSpec& spec = *truth.scene();
  NodeListener listener;
  NodeProcess node(dir, config);
  // Let the node subscribe (its first health message says it runs).
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 30s));

  ScenarioRenderer renderer;
  REQUIRE(renderer.init(spec).ok());
  const int w = spec.camera.camera.width;
  const int h = spec.camera.camera.height;
  fidpose::image_t image = grayImageMessage(w, h);
  std::vector<std::uint8_t> wire(static_cast<std::size_t>(w) * h + 1024);
  constexpr int kFrames = 20;
  for (int k = 0; k < kFrames; ++k) {
    REQUIRE(renderer.renderFrame(k).ok());
    REQUIRE(renderer.exposeFrame(0, ImageViewMut{image.data.data(), w, h, w}).ok());
    image.frame_seq = k;
    image.utime = 1'000'000 + k * 100'000;
    const platform::EncodeResult r = platform::encodeInto(image, std::span<std::uint8_t>(wire));
    REQUIRE(r.ok());
    listener.publish("FIDPOSE_IMAGE", std::vector<std::uint8_t>(wire.begin(), wire.begin() + r.size));
    listener.waitFor([] { return false; }, 250ms);  // 4 frames a second, receiving meanwhile
  }
  listener.waitFor([&] { return !listener.poses.empty() && listener.poses.back().frame_seq == kFrames - 1; },
                   10s);
  INFO(node.log());
  CHECK(listener.refused == 0);
  const Accuracy a = accuracy(listener.poses, truth);
  // A 1.2 MB frame is many datagrams, and the namespace's UDP buffers are small: some frames may be lost
  // on the way, but those that arrive are tracked.
  INFO(listener.poses.size() << " poses, " << a.ok << " OK");
  CHECK(listener.poses.size() >= 8);
  CHECK(a.ok >= static_cast<int>(listener.poses.size()) * 8 / 10);
  CHECK(a.worst_position_mm < 10.0);
  CHECK(a.worst_rotation_deg < 1.0);
  CHECK(node.stop() == 0);
}

}  // namespace
}  // namespace fidpose::test
