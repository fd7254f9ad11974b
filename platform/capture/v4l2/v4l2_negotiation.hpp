// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>

#include "core/status.hpp"
#include "platform/capture/v4l2/v4l2_pixel_formats.hpp"
#include "platform/capture/v4l2/v4l2_syscalls.hpp"

namespace fidpose::platform {

/// What the driver agreed to: the format, the size it chose (the nearest to the request), its row pitch,
/// the frame rate it reports and the buffers it gave.
struct V4l2Negotiated {
  const V4l2FormatInfo* format = nullptr;
  int width = 0;                   ///< pixels
  int height = 0;                  ///< pixels
  std::size_t bytes_per_line = 0;  ///< the driver's row pitch in bytes (padding included)
  std::size_t frame_bytes = 0;     ///< bytes a complete frame fills (bytes_per_line x rows, NV12's CbCr too)
  double fps = 0.0;                ///< frames per second as the driver reports it (0: it does not say)
  int buffers = 0;                 ///< mmap buffers in use
  char driver[16] = {};            ///< the driver's name (VIDIOC_QUERYCAP)
  char card[32] = {};              ///< the device's name (VIDIOC_QUERYCAP)
};

/// VIDIOC_QUERYCAP: requires single-planar video capture with streaming (mmap) I/O and records the names.
/// Multi-planar-only devices (V4L2_CAP_VIDEO_CAPTURE_MPLANE without V4L2_CAP_VIDEO_CAPTURE) are refused:
/// the source uses the single-planar API, in which NV12 is one contiguous buffer. kInvalidArgument for a
/// device that cannot be used, kUnavailable when it is gone.
Status queryV4l2Capabilities(V4l2Syscalls& sys, int fd, V4l2Negotiated* out);

/// VIDIOC_ENUM_FMT: `*chosen` becomes `wanted` when the device offers it, or with `wanted` null the first
/// format in the device's list that the source can read. kInvalidArgument when there is none.
Status chooseV4l2Format(V4l2Syscalls& sys, int fd, const V4l2FormatInfo* wanted,
                        const V4l2FormatInfo** chosen);

/// VIDIOC_S_FMT: asks for `width` x `height` pixels in `format` and takes what the driver returns (its
/// nearest size and its bytesperline) into `out`. kInvalidArgument when the driver substitutes another pixel
/// format or returns an unusable row pitch; kUnavailable when the device is busy or gone.
Status setV4l2Format(V4l2Syscalls& sys, int fd, const V4l2FormatInfo& format, int width, int height,
                     V4l2Negotiated* out);

/// VIDIOC_G_PARM / VIDIOC_S_PARM: asks for `fps` frames per second (0: keep the driver's) when the driver
/// lets the frame interval be set, and writes the rate it then reports (0 when it reports none) to
/// `*actual_fps`. Drivers without these ioctls are not an error. kUnavailable when the device is gone.
Status setV4l2FrameRate(V4l2Syscalls& sys, int fd, double fps, double* actual_fps);

}  // namespace fidpose::platform
