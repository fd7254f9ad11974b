// SPDX-License-Identifier: Apache-2.0
// The frame-path messages encode into a buffer sized at init without a single heap allocation, at
// capacity; their checked decode does not allocate either; a refused hostile image does not allocate.
#include <catch2/catch.hpp>

#include <vector>

#include "platform/lcm/fixed_encoder.hpp"
#include "support/alloc_counter.hpp"
#include "test_messages.hpp"

using namespace fidpose;
using namespace fidpose::platform;

TEST_CASE("pose and detections encode at capacity without allocating", "[platform_lcm][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  FixedEncoder pose_encoder;
  FixedEncoder detections_encoder;
  REQUIRE(pose_encoder.init(MessageRules<pose_t>::encodedSize()).ok());
  REQUIRE(detections_encoder.init(MessageRules<detections_t>::encodedSize()).ok());
  pose_t pose = test::makePose(1);
  detections_t detections = test::makeDetections(2, detections_t::MAX_MARKERS);
  std::vector<std::uint8_t> pose_bytes;
  std::vector<std::uint8_t> detections_bytes;
  pose_bytes.reserve(MessageRules<pose_t>::encodedSize());
  detections_bytes.reserve(MessageRules<detections_t>::encodedSize());

  const test::AllocationScope scope;
  int encoded = 0;
  for (int frame = 0; frame < 200; ++frame) {
    pose.frame_seq = frame;
    pose.cov_C_T[frame % 36] += 1e-9;
    detections.frame_seq = frame;
    detections.markers[frame % detections_t::MAX_MARKERS].corners_px[frame % 4][0] += 0.25f;
    encoded += pose_encoder.encode(pose).ok() ? 1 : 0;
    encoded += detections_encoder.encode(detections).ok() ? 1 : 0;
  }
  CHECK(scope.count() == 0);
  CHECK(encoded == 400);
  CHECK(pose_encoder.bytes().size() == MessageRules<pose_t>::encodedSize());
  CHECK(detections_encoder.bytes().size() == MessageRules<detections_t>::encodedSize());
}

TEST_CASE("pose and detections decode without allocating", "[platform_lcm][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  const std::vector<std::uint8_t> pose_wire = test::encodeToVector(test::makePose(1));
  const std::vector<std::uint8_t> detections_wire =
      test::encodeToVector(test::makeDetections(2, detections_t::MAX_MARKERS));
  pose_t pose{};
  detections_t detections{};
  const test::AllocationScope scope;
  int decoded = 0;
  for (int k = 0; k < 50; ++k) {
    decoded += decodeChecked(std::span<const std::uint8_t>(pose_wire), 1 << 16, &pose).ok() ? 1 : 0;
    decoded +=
        decodeChecked(std::span<const std::uint8_t>(detections_wire), 1 << 16, &detections).ok() ? 1 : 0;
  }
  CHECK(scope.count() == 0);
  CHECK(decoded == 100);
  CHECK(detections.num_markers == detections_t::MAX_MARKERS);
}

TEST_CASE("an image reused at capacity encodes and decodes without allocating", "[platform_lcm][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  const image_t image = test::makeImage(3, 160, 120, 160);
  FixedEncoder encoder;
  REQUIRE(encoder.init(imageEncodedSize(160 * 120)).ok());
  image_t received{};
  received.data.reserve(160 * 120);
  const test::AllocationScope scope;
  REQUIRE(encoder.encode(image).ok());
  REQUIRE(decodeChecked(encoder.bytes(), imageEncodedSize(160 * 120), &received).ok());
  CHECK(scope.count() == 0);
  CHECK(received.data == image.data);
}

TEST_CASE("a refused hostile image allocates nothing", "[platform_lcm][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  std::vector<std::uint8_t> wire = test::encodeToVector(test::makeImage(4, 16, 16, 16));
  const std::size_t count_offset = imageEncodedSize(0) - 4;
  for (int k = 0; k < 4; ++k) wire[count_offset + k] = k == 0 ? 0x00 : 0xff;  // 16 MiB - 1 claimed
  image_t out{};
  const test::AllocationScope scope;
  const Status s = decodeChecked(std::span<const std::uint8_t>(wire), 1 << 26, &out);
  CHECK(scope.count() == 0);
  CHECK_FALSE(s.ok());
}
