// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/lcm_image/image_wire.hpp"

#include "platform/lcm/message_rules.hpp"

namespace fidpose::platform {
namespace {

std::int16_t wireInt16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(
      static_cast<std::uint16_t>((std::uint16_t{p[0]} << 8) | std::uint16_t{p[1]}));
}

Status refuse(const char* why) { return Status::failure(StatusCode::kParseError, why); }

}  // namespace

Status parseImageWire(std::span<const std::uint8_t> bytes, std::int64_t fingerprint, int max_width,
                      int max_height, ImageWire* out) {
  if (bytes.size() < kImageWireHeaderBytes) return refuse("image_t: shorter than its fixed fields");
  const std::uint8_t* p = bytes.data();
  if (lcmWireInt64(p) != fingerprint) return refuse("image_t: fingerprint is not fidpose.image_t's");
  ImageWire w;
  w.utime = lcmWireInt64(p + 8);
  w.frame_seq = lcmWireInt64(p + 16);
  w.width = lcmWireInt32(p + 24);
  w.height = lcmWireInt32(p + 28);
  w.stride = lcmWireInt32(p + 32);
  w.pixel_format = static_cast<std::int8_t>(p[36]);
  w.scale = wireInt16(p + 37);
  const std::int32_t num_bytes = lcmWireInt32(p + 39);
  if (num_bytes < 0 || num_bytes > image_t::MAX_BYTES)
    return refuse("image_t: num_bytes outside 0..MAX_BYTES");
  if (bytes.size() != kImageWireHeaderBytes + static_cast<std::size_t>(num_bytes))
    return refuse("image_t: num_bytes disagrees with the message length");
  if (w.width <= 0 || w.height <= 0) return refuse("image_t: width and height must be positive");
  if (w.width > max_width || w.height > max_height)
    return refuse("image_t: larger than the capture's max_width x max_height");
  if (w.stride < w.width) return refuse("image_t: stride smaller than width");
  if (static_cast<std::int64_t>(w.stride) * w.height != num_bytes)
    return refuse("image_t: num_bytes is not stride * height");
  if (w.pixel_format != image_t::FORMAT_GRAY8) return refuse("image_t: pixel_format is not FORMAT_GRAY8");
  if (w.scale < 1) return refuse("image_t: scale must be >= 1");
  w.pixels = p + kImageWireHeaderBytes;
  *out = w;
  return Status::success();
}

}  // namespace fidpose::platform
