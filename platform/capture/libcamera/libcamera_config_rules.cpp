// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/libcamera/libcamera_config_rules.hpp"

#include <cmath>

#include "platform/capture/libcamera/grey_format.hpp"

namespace fidpose::platform {

Status validateLibcameraConfig(const LibcameraConfig& config) {
  if (config.width <= 0 || config.width > kLibcameraMaxSide)
    return Status::failure(StatusCode::kInvalidArgument, "libcamera: width must be 1..16384");
  if (config.height <= 0 || config.height > kLibcameraMaxSide)
    return Status::failure(StatusCode::kInvalidArgument, "libcamera: height must be 1..16384");
  if (!std::isfinite(config.fps) || config.fps < 0.0 || config.fps > 1000.0)
    return Status::failure(StatusCode::kInvalidArgument, "libcamera: fps must be 0..1000");
  if (config.buffers < 2 || config.buffers > 32)
    return Status::failure(StatusCode::kInvalidArgument, "libcamera: buffers must be 2..32");
  if (config.reopen_interval_ms < 0)
    return Status::failure(StatusCode::kInvalidArgument, "libcamera: reopen_interval_ms must be >= 0");
  if (!config.pixel_format.empty()) {
    bool known = false;
    for (const GreyFormat& f : greyFormats()) known = known || config.pixel_format == f.name;
    if (!known)
      return Status::failure(
          StatusCode::kInvalidArgument,
          "libcamera: pixel_format must be R8, YUV420, NV12, NV21, YUYV, UYVY, YVYU, VYUY or empty");
  }
  return Status::success();
}

std::int64_t frameDurationUs(double fps) {
  if (!(fps > 0.0)) return 0;
  return static_cast<std::int64_t>(std::llround(1e6 / fps));
}

}  // namespace fidpose::platform
