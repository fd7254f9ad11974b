// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/v4l2/v4l2_source.hpp"

#include <linux/videodev2.h>
#include <poll.h>

#include <algorithm>
#include <cerrno>

#include "core/time_arith.hpp"

namespace fidpose::platform {
namespace {

// A queue that keeps failing (vb2 holds an error state until STREAMOFF) is restarted after this many
// failed frames in a row.
constexpr int kRestartAfterErrors = 8;

bool gone(int result) { return result == -ENODEV || result == -ENXIO; }

Status unavailable(const char* what) { return Status::failure(StatusCode::kUnavailable, what); }
Status ioError(const char* what) { return Status::failure(StatusCode::kIoError, what); }

}  // namespace

V4l2Source::V4l2Source(const V4l2Config& config, V4l2Syscalls* sys) : config_(config), sys_(sys) {}

V4l2Source::~V4l2Source() {
  stop();
  closeDevice();
  for (Slot& slot : slots_) unmapSlot(slot);
}

Status V4l2Source::startStreaming() {
  requeueFreeSlots();
  if (fd_ < 0) return unavailable("the device went away (unplugged)");
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  const int result = sys_->ioctl(fd_, VIDIOC_STREAMON, &type);
  if (gone(result)) {
    deviceLost();
    return unavailable("the device went away (unplugged)");
  }
  if (result < 0) return ioError("VIDIOC_STREAMON failed");
  streaming_ = true;
  consecutive_errors_ = 0;
  return Status::success();
}

void V4l2Source::requeueFreeSlots() {
  for (int index = 0; index < slot_count_ && fd_ >= 0; ++index) {
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    if (slot.mapped == nullptr || slot.queued || slot.held || slot.orphan) continue;
    v4l2_buffer buffer{};
    buffer.index = static_cast<std::uint32_t>(index);
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    const int result = sys_->ioctl(fd_, VIDIOC_QBUF, &buffer);
    if (result == 0) {
      slot.queued = true;
    } else if (gone(result)) {
      deviceLost();
    } else {
      ++stats_.errors;  // tried again on the next acquire
    }
  }
}

void V4l2Source::unmapSlot(Slot& slot) {
  if (slot.mapped != nullptr) {
    sys_->munmap(slot.mapped, slot.length);
  }
  slot = Slot{};
}

void V4l2Source::closeDevice() {
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    sys_->ioctl(fd_, VIDIOC_STREAMOFF, &type);  // fails harmlessly on a device that is gone
  }
  streaming_ = false;
  for (int index = 0; index < slot_count_; ++index) {
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    if (slot.held) {
      slot.orphan = true;  // its view stays valid until release()
      slot.queued = false;
    } else {
      unmapSlot(slot);
    }
  }
  if (fd_ >= 0) {
    sys_->close(fd_);
    fd_ = -1;
  }
}

void V4l2Source::deviceLost() {
  closeDevice();
  state_ = CaptureState::kReopening;
  last_open_attempt_ns_ = sys_->monotonicNs();
}

Status V4l2Source::reopenWhenDue(int timeout_ms) {
  const std::int64_t interval_ns = static_cast<std::int64_t>(config_.reopen_interval_ms) * 1000000;
  const std::int64_t due_ns = last_open_attempt_ns_ + interval_ns;
  std::int64_t now_ns = sys_->monotonicNs();
  if (held_count_ > 0 || now_ns < due_ns) {
    // Wait as a frame wait would (a poll without descriptors sleeps), so a caller's loop does not spin.
    // A negative timeout (wait for ever) waits one reopen interval, or until the next attempt is due.
    const std::int64_t until_due_ms =
        held_count_ > 0 ? config_.reopen_interval_ms : (due_ns - now_ns + 999999) / 1000000;
    std::int64_t wait_ms = timeout_ms < 0 ? until_due_ms : timeout_ms;
    if (held_count_ == 0) wait_ms = std::min(wait_ms, until_due_ms);
    if (wait_ms > 0) {
      short revents = 0;
      sys_->poll(-1, 0, static_cast<int>(wait_ms), &revents);
    }
    now_ns = sys_->monotonicNs();
    if (held_count_ > 0) return unavailable("the device went away; waiting for held frames before reopening");
    if (now_ns < due_ns) return unavailable("the device went away; waiting to reopen it");
  }
  Status status = openDevice(false);
  if (status.ok()) status = startStreaming();
  if (!status.ok()) {
    closeDevice();
    if (status.code == StatusCode::kInvalidArgument) {
      state_ = CaptureState::kFailed;
      failure_ = status.detail;
    } else {
      state_ = CaptureState::kReopening;
    }
    return unavailable(status.detail);
  }
  ++stats_.reopens;
  state_ = CaptureState::kStreaming;
  sequence_base_ = next_sequence_;
  have_sequence_ = false;
  return Status::success();
}

Status V4l2Source::start() {
  if (state_ == CaptureState::kFailed) return unavailable(failure_);
  if (state_ == CaptureState::kStreaming) return Status::success();
  stats_ = CaptureStats{};
  if (fd_ < 0) {
    // The device went away before or while stopped: try it now, then keep trying from acquire().
    state_ = CaptureState::kReopening;
    last_open_attempt_ns_ =
        sys_->monotonicNs() - static_cast<std::int64_t>(config_.reopen_interval_ms) * 1000000;
    return reopenWhenDue(0);
  }
  const Status status = startStreaming();
  if (!status.ok()) return status;
  state_ = CaptureState::kStreaming;
  return Status::success();
}

void V4l2Source::stop() {
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (gone(sys_->ioctl(fd_, VIDIOC_STREAMOFF, &type))) closeDevice();
  }
  streaming_ = false;
  for (Slot& slot : slots_) {
    if (slot.orphan) unmapSlot(slot);
    slot.queued = false;  // STREAMOFF gives every buffer back
    slot.held = false;
  }
  held_count_ = 0;
  if (state_ != CaptureState::kFailed) state_ = CaptureState::kClosed;
}

Status V4l2Source::acquire(int timeout_ms, CapturedFrame* frame) {
  if (state_ == CaptureState::kClosed) return unavailable("the source is not started");
  if (state_ == CaptureState::kFailed) return unavailable(failure_);
  if (state_ == CaptureState::kReopening) {
    const Status status = reopenWhenDue(timeout_ms);
    if (!status.ok()) return status;
  }
  if (held_count_ >= slot_count_ - 1) {
    return Status::failure(StatusCode::kCapacityExceeded,
                           "all buffers but one are held; release a frame first");
  }
  requeueFreeSlots();
  if (state_ != CaptureState::kStreaming) return unavailable("the device went away (unplugged)");
  short revents = 0;
  const int ready = sys_->poll(fd_, POLLIN, timeout_ms, &revents);
  if (ready == 0 || ready == -EINTR) {
    ++stats_.timeouts;
    return Status::failure(StatusCode::kTimeout, "no frame within the timeout");
  }
  if (ready < 0) {
    ++stats_.errors;
    return ioError("poll on the device failed");
  }
  return dequeue(revents, frame);
}

Status V4l2Source::dequeue(short revents, CapturedFrame* frame) {
  if ((revents & POLLNVAL) != 0) {
    deviceLost();
    return unavailable("the device's descriptor became invalid");
  }
  v4l2_buffer buffer{};
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_MMAP;
  const int result = sys_->ioctl(fd_, VIDIOC_DQBUF, &buffer);
  if (gone(result)) {
    deviceLost();
    return unavailable("the device went away (unplugged)");
  }
  if (result == -EAGAIN && (revents & (POLLERR | POLLHUP)) == 0) {
    ++stats_.timeouts;  // woken without a frame
    return Status::failure(StatusCode::kTimeout, "no frame within the timeout");
  }
  const char* failure = nullptr;
  if (result == -EAGAIN) {
    failure = "the device reported an error and gave no frame";
  } else if (result == -EIO) {
    failure = "VIDIOC_DQBUF failed (EIO)";
  } else if (result < 0) {
    failure = "VIDIOC_DQBUF failed";
  } else if (buffer.index >= static_cast<std::uint32_t>(slot_count_)) {
    failure = "the driver returned an unknown buffer";
    ++stats_.bad_buffers;
  } else if (!slots_[buffer.index].queued || slots_[buffer.index].held) {
    // Not the driver's to give (never queued, or a frame we still hold): taking it would hand one buffer
    // out twice or re-queue memory in use. Refused, nothing re-queued, the slot's state untouched.
    failure = "the driver returned a buffer that was not queued";
    ++stats_.bad_buffers;
  } else {
    slots_[buffer.index].queued = false;
    if ((buffer.flags & V4L2_BUF_FLAG_ERROR) != 0) {
      failure = "the driver flagged the frame as corrupt";
    } else if (buffer.bytesused < negotiated_.frame_bytes) {
      failure = "short frame (bytesused less than the image)";
    } else {
      return frameFromBuffer(buffer, frame);
    }
    requeueFreeSlots();
  }
  ++stats_.errors;
  if (++consecutive_errors_ >= kRestartAfterErrors && state_ == CaptureState::kStreaming) {
    restartStreaming();
  }
  return ioError(failure);
}

void V4l2Source::restartStreaming() {
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (gone(sys_->ioctl(fd_, VIDIOC_STREAMOFF, &type))) {
    deviceLost();
    return;
  }
  streaming_ = false;
  for (int index = 0; index < slot_count_; ++index) slots_[static_cast<std::size_t>(index)].queued = false;
  if (!startStreaming().ok() && state_ == CaptureState::kStreaming) {
    ++stats_.errors;  // STREAMON refused: tried again after the next run of failures
    consecutive_errors_ = 0;
  }
}

Status V4l2Source::frameFromBuffer(const v4l2_buffer& buffer, CapturedFrame* frame) {
  const int index = static_cast<int>(buffer.index);
  Slot& slot = slots_[buffer.index];
  const V4l2FormatInfo& info = *negotiated_.format;
  const int width = negotiated_.width;
  const int height = negotiated_.height;
  if (info.y_plane_in_place) {
    frame->image =
        ImageView{slot.mapped, width, height, static_cast<std::ptrdiff_t>(negotiated_.bytes_per_line)};
  } else {
    const std::size_t plane = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    std::uint8_t* out = planes_.data() + plane * static_cast<std::size_t>(index);
    convertToGrey(info, slot.mapped, negotiated_.bytes_per_line, ImageViewMut{out, width, height, width});
    frame->image = ImageView{out, width, height, width};
  }
  const std::int64_t now_ns = sys_->monotonicNs();
  if ((buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
    // Saturating: a driver's stamp cannot overflow (a wild one is replaced by the node's window).
    frame->t_capture_us =
        saturatingAdd(saturatingMul(static_cast<std::int64_t>(buffer.timestamp.tv_sec), 1000000),
                      static_cast<std::int64_t>(buffer.timestamp.tv_usec));
  } else {
    frame->t_capture_us = now_ns / 1000;  // no monotonic driver stamp: the time it was dequeued
  }
  // The driver's counter restarts after a reopen; sequence_base_ keeps ours increasing. A 32-bit wrap of
  // the driver's counter (years of streaming) is not handled.
  const std::uint64_t sequence = sequence_base_ + buffer.sequence;
  if (have_sequence_ && sequence > next_sequence_) stats_.source_lost += sequence - next_sequence_;
  next_sequence_ = std::max(next_sequence_, sequence + 1);
  have_sequence_ = true;
  frame->sequence = sequence;
  frame->t_ready_ns = now_ns;
  frame->scene_frame = -1;
  frame->slot = index;
  slot.held = true;
  ++held_count_;
  ++stats_.frames;
  consecutive_errors_ = 0;
  return Status::success();
}

void V4l2Source::release(int slot_index) {
  if (slot_index < 0 || slot_index >= kMaxBuffers) return;
  Slot& slot = slots_[static_cast<std::size_t>(slot_index)];
  if (!slot.held) return;
  slot.held = false;
  --held_count_;
  if (slot.orphan) {
    unmapSlot(slot);
    return;
  }
  if (streaming_) requeueFreeSlots();
}

}  // namespace fidpose::platform
