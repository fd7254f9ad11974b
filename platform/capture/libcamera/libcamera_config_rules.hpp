// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/status.hpp"
#include "platform/capture/capture_config.hpp"

namespace fidpose::platform {

/// Largest width or height the libcamera capture accepts, pixels.
inline constexpr int kLibcameraMaxSide = 16384;

/// Checks a LibcameraConfig before any camera is touched: width and height in 1..kLibcameraMaxSide, fps
/// finite and in 0..1000 (0: the camera's default), buffers 2..32, reopen_interval_ms >= 0, pixel_format one
/// of the known names or empty. kInvalidArgument naming the field otherwise.
Status validateLibcameraConfig(const LibcameraConfig& config);

/// The frame duration for `fps`, microseconds, rounded (0 when fps is 0: leave the camera's default).
std::int64_t frameDurationUs(double fps);

}  // namespace fidpose::platform
