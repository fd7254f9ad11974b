// SPDX-License-Identifier: Apache-2.0
// The LCM image wire parser (platform/capture/lcm_image/image_wire.hpp) on arbitrary bytes: never
// crashes or reads outside the message; what it accepts keeps every rule it promises, and agrees with
// the generated image_t decoder behind decodeChecked.
#include <algorithm>

#include "fidpose/image_t.hpp"
#include "fuzz_input.hpp"
#include "platform/capture/lcm_image/image_wire.hpp"
#include "platform/lcm/fixed_encoder.hpp"

namespace {

constexpr int kMaxWidth = 640;
constexpr int kMaxHeight = 480;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  const std::span<const std::uint8_t> bytes(data, size);
  platform::ImageWire wire;
  wire.width = -5;
  const Status status = platform::parseImageWire(bytes, image_t::getHash(), kMaxWidth, kMaxHeight, &wire);
  if (!status.ok()) {
    FUZZ_CHECK(wire.width == -5 && wire.pixels == nullptr);
    return 0;
  }
  FUZZ_CHECK(wire.width > 0 && wire.width <= kMaxWidth && wire.height > 0 && wire.height <= kMaxHeight);
  FUZZ_CHECK(wire.stride >= wire.width && wire.scale >= 1 && wire.pixel_format == image_t::FORMAT_GRAY8);
  const std::size_t pixel_bytes =
      static_cast<std::size_t>(wire.stride) * static_cast<std::size_t>(wire.height);
  FUZZ_CHECK(wire.pixels >= data && wire.pixels + pixel_bytes == data + size);
  // Every pixel byte is inside the message (ASan checks the reads).
  unsigned sum = 0;
  for (std::size_t i = 0; i < pixel_bytes; ++i) sum += wire.pixels[i];
  // The generated decoder reads the same message to the same fields.
  static image_t msg;
  FUZZ_CHECK(platform::decodeChecked(bytes, size, &msg).ok());
  FUZZ_CHECK(msg.utime == wire.utime && msg.frame_seq == wire.frame_seq && msg.width == wire.width &&
             msg.height == wire.height && msg.stride == wire.stride && msg.scale == wire.scale);
  FUZZ_CHECK(std::equal(msg.data.begin(), msg.data.end(), wire.pixels) && sum < 0xFFFFFFFFu);
  return 0;
}
