// SPDX-License-Identifier: Apache-2.0
#include "platform/lcm/message_rules.hpp"

#include <cstring>

namespace fidpose::platform {
namespace {

constexpr std::size_t kSignatureBytes = 32;

Status checkFixedLength(std::size_t size, std::size_t expected) {
  if (size < expected) return Status::failure(StatusCode::kParseError, "message truncated");
  if (size > expected) {
    return Status::failure(StatusCode::kParseError, "message longer than its type's fixed length");
  }
  return Status::success();
}

// Encoded lengths of the messages with empty variable-length arrays. The count field is the last fixed
// field before the array (image_t.lcm and map_upload_t.lcm keep it so), which puts it at a known offset.
std::size_t emptyImageSize() {
  static const std::size_t size = static_cast<std::size_t>(image_t{}.getEncodedSize());
  return size;
}
std::size_t emptyMapUploadSize() {
  static const std::size_t size = static_cast<std::size_t>(map_upload_t{}.getEncodedSize());
  return size;
}
std::size_t mapMarkerSize() {
  static const std::size_t size = static_cast<std::size_t>(map_marker_t{}._getEncodedSizeNoHash());
  return size;
}

}  // namespace

std::size_t MessageRules<pose_t>::encodedSize() {
  static const std::size_t size = static_cast<std::size_t>(pose_t{}.getEncodedSize());
  return size;
}

Status MessageRules<pose_t>::checkWire(std::span<const std::uint8_t> bytes) {
  return checkFixedLength(bytes.size(), encodedSize());
}

Status MessageRules<pose_t>::checkDecoded(const pose_t& msg) {
  if (msg.status < pose_t::STATUS_OK || msg.status > pose_t::STATUS_NO_MAP) {
    return Status::failure(StatusCode::kParseError, "pose status is not a known STATUS_* value");
  }
  return Status::success();
}

std::size_t MessageRules<detections_t>::encodedSize() {
  static const std::size_t size = static_cast<std::size_t>(detections_t{}.getEncodedSize());
  return size;
}

Status MessageRules<detections_t>::checkEncodable(const detections_t& msg) {
  if (msg.num_markers < 0 || msg.num_markers > detections_t::MAX_MARKERS) {
    return Status::failure(StatusCode::kInvalidArgument, "detections num_markers outside 0..MAX_MARKERS");
  }
  if (msg.num_dropped < 0) {
    return Status::failure(StatusCode::kInvalidArgument, "detections num_dropped negative");
  }
  return Status::success();
}

Status MessageRules<detections_t>::checkWire(std::span<const std::uint8_t> bytes) {
  return checkFixedLength(bytes.size(), encodedSize());
}

std::size_t MessageRules<health_t>::encodedSize() {
  static const std::size_t size = static_cast<std::size_t>(health_t{}.getEncodedSize());
  return size;
}

Status MessageRules<health_t>::checkWire(std::span<const std::uint8_t> bytes) {
  return checkFixedLength(bytes.size(), encodedSize());
}

std::size_t MessageRules<map_ack_t>::encodedSize() {
  static const std::size_t size = static_cast<std::size_t>(map_ack_t{}.getEncodedSize());
  return size;
}

Status MessageRules<map_ack_t>::checkWire(std::span<const std::uint8_t> bytes) {
  return checkFixedLength(bytes.size(), encodedSize());
}

Status MessageRules<map_ack_t>::checkDecoded(const map_ack_t& msg) {
  if (msg.accepted != 0 && msg.accepted != 1) {
    return Status::failure(StatusCode::kParseError, "map ack accepted is neither 0 nor 1");
  }
  if (std::memchr(msg.reason_text, 0, sizeof(msg.reason_text)) == nullptr) {
    return Status::failure(StatusCode::kParseError, "map ack reason_text has no terminating NUL");
  }
  return Status::success();
}

Status MessageRules<map_ack_t>::checkEncodable(const map_ack_t& msg) {
  const Status decoded = checkDecoded(msg);
  if (decoded.ok()) return decoded;
  return Status::failure(StatusCode::kInvalidArgument, decoded.detail);
}

Status MessageRules<image_t>::checkEncodable(const image_t& msg) {
  if (msg.num_bytes < 0 || msg.num_bytes > image_t::MAX_BYTES) {
    return Status::failure(StatusCode::kInvalidArgument, "image num_bytes outside 0..MAX_BYTES");
  }
  if (msg.data.size() < static_cast<std::size_t>(msg.num_bytes)) {
    return Status::failure(StatusCode::kInvalidArgument, "image data holds fewer than num_bytes bytes");
  }
  return Status::success();
}

Status MessageRules<image_t>::checkWire(std::span<const std::uint8_t> bytes) {
  const std::size_t fixed = emptyImageSize();
  if (bytes.size() < fixed) return Status::failure(StatusCode::kParseError, "message truncated");
  const std::int32_t num_bytes = lcmWireInt32(bytes.data() + fixed - 4);
  if (num_bytes < 0) return Status::failure(StatusCode::kParseError, "image num_bytes negative");
  if (num_bytes > image_t::MAX_BYTES) {
    return Status::failure(StatusCode::kCapacityExceeded, "image num_bytes over MAX_BYTES");
  }
  if (fixed + static_cast<std::size_t>(num_bytes) != bytes.size()) {
    return Status::failure(StatusCode::kParseError, "image num_bytes disagrees with the message length");
  }
  return Status::success();
}

Status MessageRules<image_t>::checkDecoded(const image_t& msg) {
  if (msg.width <= 0 || msg.height <= 0) {
    return Status::failure(StatusCode::kParseError, "image width or height not positive");
  }
  if (msg.stride < msg.width) return Status::failure(StatusCode::kParseError, "image stride below width");
  if (std::int64_t{msg.stride} * msg.height != msg.num_bytes) {
    return Status::failure(StatusCode::kParseError, "image num_bytes is not stride * height");
  }
  if (msg.pixel_format != image_t::FORMAT_GRAY8) {
    return Status::failure(StatusCode::kParseError, "image pixel_format unknown");
  }
  if (msg.scale < 1) return Status::failure(StatusCode::kParseError, "image scale below 1");
  return Status::success();
}

Status MessageRules<map_upload_t>::checkEncodable(const map_upload_t& msg) {
  if (msg.num_markers < 0 || msg.num_markers > map_upload_t::MAX_MARKERS) {
    return Status::failure(StatusCode::kInvalidArgument, "map num_markers outside 0..MAX_MARKERS");
  }
  if (msg.markers.size() < static_cast<std::size_t>(msg.num_markers)) {
    return Status::failure(StatusCode::kInvalidArgument, "map markers holds fewer than num_markers markers");
  }
  return Status::success();
}

Status MessageRules<map_upload_t>::checkWire(std::span<const std::uint8_t> bytes) {
  const std::size_t fixed = emptyMapUploadSize();
  if (bytes.size() < fixed) return Status::failure(StatusCode::kParseError, "message truncated");
  const std::int32_t num_markers = lcmWireInt32(bytes.data() + fixed - kSignatureBytes - 4);
  if (num_markers < 0) return Status::failure(StatusCode::kParseError, "map num_markers negative");
  if (num_markers > map_upload_t::MAX_MARKERS) {
    return Status::failure(StatusCode::kCapacityExceeded, "map num_markers over MAX_MARKERS");
  }
  if (mapUploadEncodedSize(static_cast<std::size_t>(num_markers)) != bytes.size()) {
    return Status::failure(StatusCode::kParseError, "map num_markers disagrees with the message length");
  }
  return Status::success();
}

std::size_t imageEncodedSize(std::size_t num_bytes) { return emptyImageSize() + num_bytes; }

std::size_t mapUploadEncodedSize(std::size_t num_markers) {
  return emptyMapUploadSize() + num_markers * mapMarkerSize();
}

}  // namespace fidpose::platform
