// SPDX-License-Identifier: Apache-2.0
#pragma once

// The wire format of fidpose::image_t (platform/lcm/types/image_t.lcm), checked field by field without
// decoding into the generated type (whose std::vector would allocate): the bench camera's frames are
// received on the frame path.

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.hpp"

namespace fidpose::platform {

/// Bytes of an encoded image_t before its pixel data: fingerprint (8), utime (8), frame_seq (8), width,
/// height, stride (4 each), pixel_format (1), scale (2), num_bytes (4).
inline constexpr std::size_t kImageWireHeaderBytes = 43;

/// The fixed fields of a received image_t; `pixels` points into the message (stride * height bytes).
struct ImageWire {
  std::int64_t utime = 0;
  std::int64_t frame_seq = 0;
  int width = 0;
  int height = 0;
  int stride = 0;
  int pixel_format = 0;
  int scale = 0;
  const std::uint8_t* pixels = nullptr;
};

/// Checks an encoded image_t against `fingerprint` (image_t::getHash()) and the receiver's limits, and
/// reads its fields into `out`. Refused, with a static reason naming the field, when the message is shorter
/// than the fixed fields, the fingerprint differs, num_bytes is negative, over image_t::MAX_BYTES or
/// disagrees with the message length, width or height is not positive or exceeds `max_width` /
/// `max_height`, stride < width, num_bytes != stride * height, the pixel format is not FORMAT_GRAY8 or
/// scale < 1. Allocation-free; `out` is untouched on failure.
Status parseImageWire(std::span<const std::uint8_t> bytes, std::int64_t fingerprint, int max_width,
                      int max_height, ImageWire* out);

}  // namespace fidpose::platform
