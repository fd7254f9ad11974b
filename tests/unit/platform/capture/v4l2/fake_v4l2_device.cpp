// SPDX-License-Identifier: Apache-2.0
#include "fake_v4l2_device.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace fidpose::test {
namespace {

constexpr std::size_t kPage = 4096;
constexpr std::size_t kIoctlLogCapacity = 1 << 16;

std::size_t roundUp(std::size_t value, std::size_t multiple) {
  return multiple == 0 ? value : (value + multiple - 1) / multiple * multiple;
}

int bytesPerPixel(std::uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_Y16:
    case V4L2_PIX_FMT_Y10:
    case V4L2_PIX_FMT_YUYV: return 2;
    default: return 1;
  }
}

std::size_t sizeImage(const v4l2_pix_format& pix) {
  const std::size_t rows =
      pix.pixelformat == V4L2_PIX_FMT_NV12 ? pix.height + (pix.height + 1) / 2 : pix.height;
  return static_cast<std::size_t>(pix.bytesperline) * rows;
}

}  // namespace

FakeV4l2Spec fakeSpecFor(std::uint32_t fourcc) {
  FakeV4l2Spec spec;
  spec.formats = {fourcc};
  return spec;
}

FakeV4l2Device::FakeV4l2Device(FakeV4l2Spec spec) : spec_(std::move(spec)) {
  queued_.reserve(64);
  done_.reserve(64);
  ioctl_log_.reserve(kIoctlLogCapacity);
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.pixelformat = spec_.formats.empty() ? V4L2_PIX_FMT_GREY : spec_.formats.front();
  fmt.fmt.pix.width = static_cast<std::uint32_t>(spec_.sizes.front().first);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(spec_.sizes.front().second);
  setFormat(&fmt);
  if (!spec_.rates_fps.empty()) time_per_frame_ = {1, static_cast<std::uint32_t>(spec_.rates_fps.back())};
}

FakeV4l2Device::~FakeV4l2Device() = default;

void FakeV4l2Device::unplug() {
  plugged_ = false;
  streaming_ = false;
}

void FakeV4l2Device::replugAfterFailedOpens(int failures) { replug_after_ = failures; }

int FakeV4l2Device::open(const char* path, int flags) {
  ++open_attempts_;
  if (!plugged_) {
    if (replug_after_ > 0) {
      --replug_after_;
      return -ENOENT;
    }
    if (replug_after_ < 0) return -ENOENT;
    // Back: a new instance of the device, with nothing allocated.
    plugged_ = true;
    ++generation_;
    replug_after_ = -1;
    buffers_.clear();
    queued_.clear();
    done_.clear();
    owner_fd_ = -1;
    sequence_ = 0;
    queue_error_ = false;
  }
  if (path == nullptr || spec_.path != path) return -ENOENT;
  if ((flags & O_ACCMODE) != O_RDWR) return -EINVAL;
  const int fd = next_fd_++;
  fds_.push_back({fd, generation_});
  return fd;
}

int FakeV4l2Device::checkFd(int fd) const {
  for (const Descriptor& d : fds_) {
    if (d.number == fd) return (plugged_ && d.generation == generation_) ? 0 : -ENODEV;
  }
  return -EBADF;
}

int FakeV4l2Device::close(int fd) {
  const auto it =
      std::find_if(fds_.begin(), fds_.end(), [fd](const Descriptor& d) { return d.number == fd; });
  if (it == fds_.end()) return -EBADF;
  const bool current = it->generation == generation_;
  fds_.erase(it);
  if (current && fd == owner_fd_) {
    // The queue is released with its owner; mapped memory stays valid until unmapped.
    streamOff();
    freeBuffers();
  }
  return 0;
}

int FakeV4l2Device::ioctl(int fd, unsigned long request, void* arg) {
  if (ioctl_log_.size() < kIoctlLogCapacity) ioctl_log_.push_back(request);
  const int valid = checkFd(fd);
  if (valid < 0) return valid;
  if (arg == nullptr) return -EFAULT;
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* cap = static_cast<v4l2_capability*>(arg);
      *cap = {};
      std::strncpy(reinterpret_cast<char*>(cap->driver), "fake_v4l2", sizeof(cap->driver) - 1);
      std::strncpy(reinterpret_cast<char*>(cap->card), "Fake camera", sizeof(cap->card) - 1);
      std::strncpy(reinterpret_cast<char*>(cap->bus_info), "platform:fake", sizeof(cap->bus_info) - 1);
      cap->device_caps = spec_.capabilities;
      cap->capabilities = spec_.capabilities | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto* desc = static_cast<v4l2_fmtdesc*>(arg);
      if (desc->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || desc->index >= spec_.formats.size()) return -EINVAL;
      const std::uint32_t index = desc->index;
      *desc = {};
      desc->index = index;
      desc->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      desc->pixelformat = spec_.formats[index];
      std::strncpy(reinterpret_cast<char*>(desc->description), "fake format", sizeof(desc->description) - 1);
      return 0;
    }
    case VIDIOC_G_FMT: {
      auto* fmt = static_cast<v4l2_format*>(arg);
      if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      fmt->fmt.pix = format_;
      return 0;
    }
    case VIDIOC_S_FMT:
      if (!buffers_.empty()) return -EBUSY;  // vb2_is_busy
      return setFormat(static_cast<v4l2_format*>(arg));
    case VIDIOC_G_PARM: return getParm(static_cast<v4l2_streamparm*>(arg));
    case VIDIOC_S_PARM: return setParm(static_cast<v4l2_streamparm*>(arg));
    case VIDIOC_REQBUFS: return requestBuffers(fd, static_cast<v4l2_requestbuffers*>(arg));
    case VIDIOC_QUERYBUF: {
      auto* buffer = static_cast<v4l2_buffer*>(arg);
      return queryBuffer(*buffer, buffer);
    }
    case VIDIOC_QBUF: return queueBuffer(static_cast<v4l2_buffer*>(arg));
    case VIDIOC_DQBUF: return dequeueBuffer(static_cast<v4l2_buffer*>(arg));
    case VIDIOC_STREAMON:
      if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffers_.empty()) return -EINVAL;
      streaming_ = true;
      return 0;
    case VIDIOC_STREAMOFF:
      if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      streamOff();
      return 0;
    case VIDIOC_QUERYCTRL: return queryControl(static_cast<v4l2_queryctrl*>(arg));
    case VIDIOC_G_CTRL: {
      auto* control = static_cast<v4l2_control*>(arg);
      const FakeControl* c = findControl(control->id);
      if (c == nullptr) return -EINVAL;
      control->value = c->value;
      return 0;
    }
    case VIDIOC_S_CTRL: return setControl(*static_cast<v4l2_control*>(arg));
    default: return -ENOTTY;
  }
}

int FakeV4l2Device::setFormat(v4l2_format* fmt) {
  if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
  v4l2_pix_format& pix = fmt->fmt.pix;
  // Drivers substitute a format they have for one they do not.
  if (std::find(spec_.formats.begin(), spec_.formats.end(), pix.pixelformat) == spec_.formats.end()) {
    pix.pixelformat = spec_.formats.front();
  }
  std::pair<int, int> best = spec_.sizes.front();
  long best_distance = -1;
  for (const auto& size : spec_.sizes) {
    const long distance = std::labs(static_cast<long>(pix.width) - size.first) +
                          std::labs(static_cast<long>(pix.height) - size.second);
    if (best_distance < 0 || distance < best_distance) {
      best = size;
      best_distance = distance;
    }
  }
  if (forced_size_.first > 0) best = forced_size_;
  pix.width = static_cast<std::uint32_t>(best.first);
  pix.height = static_cast<std::uint32_t>(best.second);
  pix.field = V4L2_FIELD_NONE;
  pix.bytesperline = static_cast<std::uint32_t>(
      roundUp(static_cast<std::size_t>(best.first) * bytesPerPixel(pix.pixelformat), spec_.row_alignment));
  pix.sizeimage = static_cast<std::uint32_t>(sizeImage(pix));
  pix.colorspace = V4L2_COLORSPACE_SRGB;
  format_ = pix;
  return 0;
}

int FakeV4l2Device::getParm(v4l2_streamparm* parm) const {
  if (parm->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
  std::memset(&parm->parm, 0, sizeof(parm->parm));
  parm->parm.capture.capability = spec_.rates_fps.empty() ? 0 : V4L2_CAP_TIMEPERFRAME;
  parm->parm.capture.timeperframe = time_per_frame_;
  return 0;
}

int FakeV4l2Device::setParm(v4l2_streamparm* parm) {
  if (parm->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
  if (spec_.rates_fps.empty()) return getParm(parm);  // ignored, as drivers without intervals do
  const v4l2_fract asked = parm->parm.capture.timeperframe;
  if (asked.numerator != 0 && asked.denominator != 0) {
    const double fps = static_cast<double>(asked.denominator) / asked.numerator;
    int best = spec_.rates_fps.front();
    for (int rate : spec_.rates_fps) {
      if (std::abs(rate - fps) < std::abs(best - fps)) best = rate;
    }
    time_per_frame_ = {1, static_cast<std::uint32_t>(best)};
  }
  return getParm(parm);
}

int FakeV4l2Device::requestBuffers(int fd, v4l2_requestbuffers* request) {
  if (request->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || request->memory != V4L2_MEMORY_MMAP) return -EINVAL;
  if (owner_fd_ >= 0 && owner_fd_ != fd && !buffers_.empty()) return -EBUSY;
  if (streaming_) return -EBUSY;
  for (const Buffer& b : buffers_) {
    for (const Mapping& m : mappings_) {
      if (m.addr == b.memory) return -EBUSY;  // buffers in use
    }
  }
  freeBuffers();
  if (request->count == 0) return 0;
  const int count = std::clamp(static_cast<int>(request->count), spec_.min_buffers, spec_.max_buffers);
  const std::size_t length = format_.sizeimage;
  std::uint32_t offset = 0;
  for (int k = 0; k < count; ++k) {
    memory_.push_back(std::make_unique<std::uint8_t[]>(length));
    Buffer buffer;
    buffer.memory = memory_.back().get();
    buffer.length = length;
    buffer.offset = offset;
    offset += static_cast<std::uint32_t>(roundUp(length, kPage));
    buffers_.push_back(buffer);
  }
  owner_fd_ = fd;
  request->count = static_cast<std::uint32_t>(count);
  request->capabilities = V4L2_BUF_CAP_SUPPORTS_MMAP;
  return 0;
}

int FakeV4l2Device::queryBuffer(const v4l2_buffer& in, v4l2_buffer* out) const {
  if (in.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || in.index >= buffers_.size()) return -EINVAL;
  const Buffer& b = buffers_[in.index];
  const std::uint32_t index = in.index;
  *out = {};
  out->index = index;
  out->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  out->memory = V4L2_MEMORY_MMAP;
  out->length = static_cast<std::uint32_t>(b.length);
  out->m.offset = b.offset;
  out->bytesused = b.bytesused;
  out->flags =
      (b.queued ? V4L2_BUF_FLAG_QUEUED : 0u) | (b.done ? V4L2_BUF_FLAG_DONE : 0u) |
      (spec_.monotonic_timestamps ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN);
  return 0;
}

int FakeV4l2Device::queueBuffer(v4l2_buffer* buffer) {
  if (buffer->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer->memory != V4L2_MEMORY_MMAP) return -EINVAL;
  if (buffer->index >= buffers_.size()) return -EINVAL;
  Buffer& b = buffers_[buffer->index];
  if (b.queued || b.done) return -EINVAL;  // already owned by the driver
  b.queued = true;
  queued_.push_back(static_cast<int>(buffer->index));
  buffer->flags = V4L2_BUF_FLAG_QUEUED;
  return 0;
}

int FakeV4l2Device::dequeueBuffer(v4l2_buffer* buffer) {
  if (buffer->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer->memory != V4L2_MEMORY_MMAP) return -EINVAL;
  if (!streaming_) return -EINVAL;
  if (next_dequeue_errno_ != 0) {
    const int err = next_dequeue_errno_;
    next_dequeue_errno_ = 0;
    return -err;
  }
  if (queue_error_) return -EIO;
  if (done_.empty()) return -EAGAIN;  // the descriptor is non-blocking
  const int index = done_.front();
  done_.erase(done_.begin());
  Buffer& b = buffers_[static_cast<std::size_t>(index)];
  b.done = false;
  *buffer = {};
  buffer->index = static_cast<std::uint32_t>(index);
  buffer->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer->memory = V4L2_MEMORY_MMAP;
  buffer->bytesused = b.bytesused;
  buffer->length = static_cast<std::uint32_t>(b.length);
  buffer->m.offset = b.offset;
  buffer->field = V4L2_FIELD_NONE;
  buffer->sequence = b.sequence;
  buffer->flags = b.flags;
  buffer->timestamp.tv_sec = static_cast<decltype(buffer->timestamp.tv_sec)>(b.timestamp_ns / 1000000000);
  buffer->timestamp.tv_usec =
      static_cast<decltype(buffer->timestamp.tv_usec)>((b.timestamp_ns % 1000000000) / 1000);
  if (forced_stamp_) {
    buffer->timestamp.tv_sec = static_cast<decltype(buffer->timestamp.tv_sec)>(forced_sec_);
    buffer->timestamp.tv_usec = static_cast<decltype(buffer->timestamp.tv_usec)>(forced_usec_);
    forced_stamp_ = false;
  }
  if (misreport_index_ >= 0) {
    buffer->index = static_cast<std::uint32_t>(misreport_index_);
    misreport_index_ = -1;
  }
  return 0;
}

int FakeV4l2Device::queryControl(v4l2_queryctrl* query) const {
  const FakeControl* c = findControl(query->id);
  if (c == nullptr) return -EINVAL;
  const std::uint32_t id = query->id;
  *query = {};
  query->id = id;
  query->type = c->type;
  std::strncpy(reinterpret_cast<char*>(query->name), "fake control", sizeof(query->name) - 1);
  query->minimum = c->minimum;
  query->maximum = c->maximum;
  query->step = c->step;
  query->default_value = c->value;
  query->flags = c->flags;
  return 0;
}

int FakeV4l2Device::setControl(const v4l2_control& control) {
  FakeControl* c = findControl(control.id);
  if (c == nullptr) return -EINVAL;
  if ((c->flags & V4L2_CTRL_FLAG_READ_ONLY) != 0) return -EACCES;
  if (control.id == V4L2_CID_EXPOSURE_ABSOLUTE) {
    // The absolute exposure is only writable once auto exposure is off.
    const FakeControl* automatic = findControl(V4L2_CID_EXPOSURE_AUTO);
    if (automatic != nullptr && automatic->value != V4L2_EXPOSURE_MANUAL) return -EACCES;
  }
  std::int32_t value = control.value;
  if (c->type == V4L2_CTRL_TYPE_MENU) {
    if (value < c->minimum || value > c->maximum) return -EINVAL;
  } else {
    // The control framework clamps integers into range and onto the step grid.
    value = std::clamp(value, c->minimum, c->maximum);
    const std::int32_t step = c->step > 0 ? c->step : 1;
    value = c->minimum + (value - c->minimum + step / 2) / step * step;
    if (value > c->maximum) value -= step;
  }
  c->value = value;
  control_writes_.push_back(control.id);
  return 0;
}

int FakeV4l2Device::mmap(std::size_t length, int prot, int flags, int fd, std::int64_t offset, void** addr) {
  const int valid = checkFd(fd);
  if (valid < 0) return valid;
  if ((flags & MAP_SHARED) == 0 || (prot & PROT_READ) == 0) return -EINVAL;
  for (Buffer& b : buffers_) {
    if (static_cast<std::int64_t>(b.offset) == offset) {
      if (length == 0 || length > b.length) return -EINVAL;
      mappings_.push_back({b.memory, length});
      *addr = b.memory;
      return 0;
    }
  }
  return -EINVAL;
}

int FakeV4l2Device::munmap(void* addr, std::size_t length) {
  const auto it = std::find_if(mappings_.begin(), mappings_.end(),
                               [&](const Mapping& m) { return m.addr == addr && m.length == length; });
  if (it == mappings_.end()) return -EINVAL;
  mappings_.erase(it);
  return 0;
}

int FakeV4l2Device::poll(int fd, short events, int timeout_ms, short* revents) {
  *revents = 0;
  if (fd < 0) {  // no descriptor: a sleep
    clock_ns_ += static_cast<std::int64_t>(std::max(timeout_ms, 0)) * 1000000;
    return 0;
  }
  const int valid = checkFd(fd);
  if (valid == -EBADF) {
    *revents = POLLNVAL;
    return 1;
  }
  if (valid < 0) {
    *revents = POLLERR | POLLHUP;
    return 1;
  }
  if (!streaming_ || queue_error_) {
    *revents = POLLERR;
    return 1;
  }
  if (done_.empty() && !stalled_ && !queued_.empty()) captureFrame();
  if (!done_.empty()) {
    *revents = static_cast<short>(events & (POLLIN | POLLRDNORM));
    return 1;
  }
  clock_ns_ += static_cast<std::int64_t>(std::max(timeout_ms, 0)) * 1000000;
  return 0;
}

std::int32_t FakeV4l2Device::controlValue(std::uint32_t id) const {
  const FakeControl* c = findControl(id);
  return c == nullptr ? -1 : c->value;
}

FakeControl* FakeV4l2Device::findControl(std::uint32_t id) {
  for (FakeControl& c : spec_.controls) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

const FakeControl* FakeV4l2Device::findControl(std::uint32_t id) const {
  for (const FakeControl& c : spec_.controls) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

void FakeV4l2Device::freeBuffers() {
  buffers_.clear();
  queued_.clear();
  done_.clear();
  owner_fd_ = -1;
}

void FakeV4l2Device::streamOff() {
  streaming_ = false;
  queue_error_ = false;
  for (Buffer& b : buffers_) b.queued = b.done = false;
  queued_.clear();
  done_.clear();
}

}  // namespace fidpose::test
