// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/v4l2/v4l2_negotiation.hpp"

#include <linux/videodev2.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace fidpose::platform {
namespace {

// A driver lists a handful of formats; the bound only protects against one that never says EINVAL.
constexpr std::uint32_t kMaxEnumeratedFormats = 256;

Status goneOr(int err, StatusCode code, const char* what) {
  if (err == -ENODEV || err == -ENXIO) {
    return Status::failure(StatusCode::kUnavailable, "the device went away during negotiation");
  }
  return Status::failure(code, what);
}

template <std::size_t N>
void copyName(char (&dst)[N], const __u8* src, std::size_t src_size) {
  const std::size_t n = src_size < N - 1 ? src_size : N - 1;
  std::memcpy(dst, src, n);
  dst[n] = '\0';
}

}  // namespace

Status queryV4l2Capabilities(V4l2Syscalls& sys, int fd, V4l2Negotiated* out) {
  v4l2_capability cap{};
  const int result = sys.ioctl(fd, VIDIOC_QUERYCAP, &cap);
  if (result < 0) {
    return goneOr(result, StatusCode::kInvalidArgument, "not a V4L2 device (VIDIOC_QUERYCAP failed)");
  }
  copyName(out->driver, cap.driver, sizeof(cap.driver));
  copyName(out->card, cap.card, sizeof(cap.card));
  // A node of a multi-function device reports its own capabilities in device_caps.
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
    if ((caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) != 0) {
      return Status::failure(StatusCode::kInvalidArgument,
                             "the device offers only multi-planar capture, which is not supported");
    }
    return Status::failure(StatusCode::kInvalidArgument, "not a video capture device");
  }
  if ((caps & V4L2_CAP_STREAMING) == 0) {
    return Status::failure(StatusCode::kInvalidArgument, "the device does not support streaming (mmap) I/O");
  }
  return Status::success();
}

Status chooseV4l2Format(V4l2Syscalls& sys, int fd, const V4l2FormatInfo* wanted,
                        const V4l2FormatInfo** chosen) {
  *chosen = nullptr;
  for (std::uint32_t index = 0; index < kMaxEnumeratedFormats; ++index) {
    v4l2_fmtdesc desc{};
    desc.index = index;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    const int result = sys.ioctl(fd, VIDIOC_ENUM_FMT, &desc);
    if (result == -EINVAL) {
      break;  // the end of the list
    }
    if (result < 0) {
      return goneOr(result, StatusCode::kIoError, "VIDIOC_ENUM_FMT failed");
    }
    const V4l2FormatInfo* info = v4l2FormatByFourcc(desc.pixelformat);
    if (info == nullptr || (desc.flags & V4L2_FMT_FLAG_EMULATED) != 0) {
      continue;
    }
    if (wanted == nullptr || info == wanted) {
      *chosen = info;
      return Status::success();
    }
  }
  if (wanted != nullptr) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "the device does not offer the configured pixel format");
  }
  return Status::failure(StatusCode::kInvalidArgument,
                         "the device offers none of the pixel formats GREY, Y16, Y10, YUYV, NV12");
}

Status setV4l2Format(V4l2Syscalls& sys, int fd, const V4l2FormatInfo& format, int width, int height,
                     V4l2Negotiated* out) {
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(height);
  fmt.fmt.pix.pixelformat = format.fourcc;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  const int result = sys.ioctl(fd, VIDIOC_S_FMT, &fmt);
  if (result == -EBUSY) {
    return Status::failure(StatusCode::kUnavailable,
                           "the device is busy (another program is streaming from it)");
  }
  if (result < 0) {
    return goneOr(result, StatusCode::kInvalidArgument, "the driver refused the format (VIDIOC_S_FMT)");
  }
  if (fmt.fmt.pix.pixelformat != format.fourcc) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "the driver would not set the configured pixel format");
  }
  const std::uint32_t w = fmt.fmt.pix.width;
  const std::uint32_t h = fmt.fmt.pix.height;
  if (w == 0 || h == 0 || w > 65535 || h > 65535) {
    return Status::failure(StatusCode::kInvalidArgument, "the driver returned an unusable frame size");
  }
  out->format = &format;
  out->width = static_cast<int>(w);
  out->height = static_cast<int>(h);
  const std::size_t min_bpl = v4l2MinBytesPerLine(format, out->width);
  // bytesperline 0 means "no padding" for the few drivers that leave it out.
  out->bytes_per_line = fmt.fmt.pix.bytesperline == 0 ? min_bpl : fmt.fmt.pix.bytesperline;
  if (out->bytes_per_line < min_bpl) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "the driver returned a bytesperline shorter than a row");
  }
  out->frame_bytes = v4l2FrameBytes(format, out->bytes_per_line, out->height);
  return Status::success();
}

Status setV4l2FrameRate(V4l2Syscalls& sys, int fd, double fps, double* actual_fps) {
  *actual_fps = 0.0;
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  int result = sys.ioctl(fd, VIDIOC_G_PARM, &parm);
  if (result < 0) {
    if (result == -ENODEV || result == -ENXIO) {
      return goneOr(result, StatusCode::kUnavailable, "");
    }
    return Status::success();  // the driver keeps its own rate and does not say which
  }
  if (fps > 0.0 && (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0) {
    // A frame interval of 1000 / (1000 fps) seconds keeps fractional rates such as 29.97.
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(std::lround(fps * 1000.0));
    result = sys.ioctl(fd, VIDIOC_S_PARM, &parm);
    if (result == -ENODEV || result == -ENXIO) {
      return goneOr(result, StatusCode::kUnavailable, "");
    }
    if (result < 0) {
      // Refused: report the rate the driver keeps.
      parm = {};
      parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      if (sys.ioctl(fd, VIDIOC_G_PARM, &parm) < 0) {
        return Status::success();
      }
    }
  }
  const v4l2_fract interval = parm.parm.capture.timeperframe;
  if (interval.numerator != 0 && interval.denominator != 0) {
    *actual_fps = static_cast<double>(interval.denominator) / static_cast<double>(interval.numerator);
  }
  return Status::success();
}

}  // namespace fidpose::platform
