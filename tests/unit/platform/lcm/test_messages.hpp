// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include "fidpose/detections_t.hpp"
#include "fidpose/health_t.hpp"
#include "fidpose/image_t.hpp"
#include "fidpose/map_ack_t.hpp"
#include "fidpose/map_upload_t.hpp"
#include "fidpose/pose_t.hpp"

namespace fidpose::test {

// Messages with every field set to a value derived from `seed`, so that a field lost or swapped in a
// round trip shows.
pose_t makePose(std::uint32_t seed);
detections_t makeDetections(std::uint32_t seed, int num_markers);  // num_markers up to MAX_MARKERS
health_t makeHealth(std::uint32_t seed);
image_t makeImage(std::uint32_t seed, int width, int height, int stride);
map_upload_t makeMapUpload(std::uint32_t seed, int num_markers);
map_ack_t makeMapAck(std::uint32_t seed);

// The encoding of a message (allocates; test use).
template <typename Msg>
std::vector<std::uint8_t> encodeToVector(const Msg& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace fidpose::test
