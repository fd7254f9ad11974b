// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/v4l2/v4l2_source.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "platform/capture/v4l2/v4l2_controls.hpp"

// V4l2Source's set-up: the config check, opening and negotiating, the buffers and their mappings.
namespace fidpose::platform {
namespace {

bool gone(int result) { return result == -ENODEV || result == -ENXIO; }

Status unavailable(const char* what) { return Status::failure(StatusCode::kUnavailable, what); }
Status ioError(const char* what) { return Status::failure(StatusCode::kIoError, what); }
const char* openErrorText(int result) {
  switch (-result) {
    case ENOENT: return "the device node does not exist";
    case EACCES:
    case EPERM: return "permission denied opening the device";
    case EBUSY: return "the device is busy";
    case ENODEV:
    case ENXIO: return "no device behind the device node";
    default: return "the device could not be opened";
  }
}

}  // namespace

Status V4l2Source::open() {
  if (sys_ == nullptr) {
    return Status::failure(StatusCode::kInvalidArgument, "no system-call seam given");
  }
  if (fd_ >= 0 || slot_count_ > 0) {
    return Status::failure(StatusCode::kInvalidArgument, "the source is already open");
  }
  if (config_.device.empty()) {
    return Status::failure(StatusCode::kInvalidArgument, "V4l2Config::device is empty");
  }
  if (config_.buffers < 2 || config_.buffers > kMaxBuffers) {
    return Status::failure(StatusCode::kInvalidArgument, "V4l2Config::buffers must be 2..32");
  }
  if (config_.width <= 0 || config_.height <= 0 || config_.width > 65535 || config_.height > 65535) {
    return Status::failure(StatusCode::kInvalidArgument, "V4l2Config::width and height must be 1..65535");
  }
  if (!std::isfinite(config_.fps) || config_.fps < 0.0 || config_.fps > 1000.0) {
    return Status::failure(StatusCode::kInvalidArgument, "V4l2Config::fps must be 0..1000");
  }
  if (config_.reopen_interval_ms < 0) {
    return Status::failure(StatusCode::kInvalidArgument, "V4l2Config::reopen_interval_ms must be >= 0");
  }
  if (!config_.pixel_format.empty() && v4l2FormatByName(config_.pixel_format) == nullptr) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "V4l2Config::pixel_format must be GREY, Y16, Y10, YUYV, NV12 or empty");
  }
  const Status status = openDevice(true);
  if (!status.ok()) {
    closeDevice();
  }
  return status;
}

Status V4l2Source::openDevice(bool first) {
  last_open_attempt_ns_ = sys_->monotonicNs();
  const int fd = sys_->open(config_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    return unavailable(openErrorText(fd));
  }
  fd_ = fd;
  V4l2Negotiated agreed;
  Status status = queryV4l2Capabilities(*sys_, fd_, &agreed);
  const V4l2FormatInfo* wanted = first ? v4l2FormatByName(config_.pixel_format) : negotiated_.format;
  const V4l2FormatInfo* chosen = nullptr;
  if (status.ok()) status = chooseV4l2Format(*sys_, fd_, wanted, &chosen);
  if (status.ok()) {
    status = setV4l2Format(*sys_, fd_, *chosen, first ? config_.width : negotiated_.width,
                           first ? config_.height : negotiated_.height, &agreed);
  }
  if (status.ok() && !first && (agreed.width != negotiated_.width || agreed.height != negotiated_.height)) {
    status =
        Status::failure(StatusCode::kInvalidArgument, "the device came back unable to give the frame size");
  }
  if (status.ok()) status = setV4l2FrameRate(*sys_, fd_, config_.fps, &agreed.fps);
  if (status.ok()) {
    status = applyV4l2Controls(*sys_, fd_, config_.exposure_us, config_.gain, config_.sharpness,
                               first ? &warnings_ : nullptr);
  }
  if (!status.ok()) {
    return status;
  }
  negotiated_ = agreed;
  return mapBuffers(first);
}

Status V4l2Source::mapBuffers(bool first) {
  v4l2_requestbuffers request{};
  request.count = static_cast<std::uint32_t>(config_.buffers);
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  const int result = sys_->ioctl(fd_, VIDIOC_REQBUFS, &request);
  if (result == -EBUSY) return unavailable("the device's buffers are held by another program");
  if (gone(result)) return unavailable("the device went away during negotiation");
  if (result < 0) return Status::failure(StatusCode::kInvalidArgument, "the driver refused mmap streaming");
  if (request.count < 2) {
    return Status::failure(StatusCode::kInvalidArgument, "the driver gave fewer than 2 mmap buffers");
  }
  // A driver may give more buffers than asked; the surplus is never queued, so it never fills.
  const int limit = first ? kMaxBuffers : slot_capacity_;
  const int count = std::min(static_cast<int>(request.count), limit);
  slot_count_ = 0;
  for (int index = 0; index < count; ++index) {
    v4l2_buffer buffer{};
    buffer.index = static_cast<std::uint32_t>(index);
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    const int query = sys_->ioctl(fd_, VIDIOC_QUERYBUF, &buffer);
    if (gone(query)) return unavailable("the device went away during negotiation");
    if (query < 0) return ioError("VIDIOC_QUERYBUF failed");
    if (buffer.length < negotiated_.frame_bytes) {
      return Status::failure(StatusCode::kInvalidArgument, "the driver's buffers are smaller than a frame");
    }
    void* mapped = nullptr;
    const int map = sys_->mmap(buffer.length, PROT_READ, MAP_SHARED, fd_, buffer.m.offset, &mapped);
    if (map < 0)
      return gone(map) ? unavailable("the device went away during negotiation")
                       : ioError("mmap of a capture buffer failed");
    slots_[static_cast<std::size_t>(index)] = Slot{static_cast<std::uint8_t*>(mapped), buffer.length};
    slot_count_ = index + 1;
  }
  negotiated_.buffers = slot_count_;
  if (first) {
    slot_capacity_ = slot_count_;
    if (!negotiated_.format->y_plane_in_place) {
      const auto plane =
          static_cast<std::size_t>(negotiated_.width) * static_cast<std::size_t>(negotiated_.height);
      planes_.assign(plane * static_cast<std::size_t>(slot_capacity_), 0);
    }
  }
  return Status::success();
}

Status openV4l2Source(const V4l2Config& config, V4l2Syscalls* sys, std::unique_ptr<V4l2Source>* source) {
  source->reset();
  auto candidate = std::make_unique<V4l2Source>(config, sys);
  const Status status = candidate->open();
  if (!status.ok()) return status;
  *source = std::move(candidate);
  return Status::success();
}

}  // namespace fidpose::platform
