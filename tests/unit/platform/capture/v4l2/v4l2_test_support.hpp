// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include "fake_v4l2_device.hpp"
#include "platform/capture/v4l2/v4l2_source.hpp"

namespace fidpose::test {

/// A config for the fake's node: 1280x960 at 30 fps, `buffers` buffers, nothing else asked.
inline platform::V4l2Config fakeConfig(const char* pixel_format = "", int buffers = 4) {
  platform::V4l2Config config;
  config.device = "/dev/video0";
  config.width = 1280;
  config.height = 960;
  config.fps = 30.0;
  config.pixel_format = pixel_format;
  config.buffers = buffers;
  return config;
}

/// Pixels of `frame` that differ from the fake's pattern for driver sequence `sequence`.
inline int patternMismatches(const platform::CapturedFrame& frame, std::uint32_t sequence) {
  int mismatches = 0;
  for (int y = 0; y < frame.image.height; ++y) {
    for (int x = 0; x < frame.image.width; ++x) {
      mismatches += frame.image.at(x, y) == FakeV4l2Device::patternValue(x, y, sequence) ? 0 : 1;
    }
  }
  return mismatches;
}

}  // namespace fidpose::test
