// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "platform/capture/capture_config.hpp"
#include "platform/capture/frame_source.hpp"
#include "platform/capture/v4l2/v4l2_negotiation.hpp"
#include "platform/capture/v4l2/v4l2_syscalls.hpp"

struct v4l2_buffer;

namespace fidpose::platform {

/// A V4L2 capture device streamed through a fixed set of mmap buffers (single-planar API).
///
/// open() negotiates format, size and rate, sets the controls, requests and maps the buffers and allocates
/// an 8-bit plane per buffer for the formats that need converting (Y16, Y10, YUYV). GREY and NV12 frames
/// are views of the driver's buffer (bytesperline as stride), no copy. After open() nothing allocates.
///
/// When the device goes away (ENODEV: unplugged) everything is unmapped and closed, state() becomes
/// kReopening and acquire() returns kUnavailable; later acquire() calls, no more often than
/// reopen_interval_ms, open the device again, negotiate the same format and size and stream again
/// (stats().reopens). A device that comes back unable to give that format and size puts the source in
/// kFailed (failureReason()). Frames held when the device goes away stay valid until released; the
/// device is reopened only once none is held. A dequeued buffer whose index is unknown, not queued or still
/// held is refused (kIoError, stats().bad_buffers) and nothing is re-queued for it.
class V4l2Source final : public FrameSource {
 public:
  /// The most mmap buffers a source uses (V4l2Config::buffers is 2..kMaxBuffers).
  static constexpr int kMaxBuffers = 32;

  /// Borrows `sys` (it must outlive the source). Call open() next.
  V4l2Source(const V4l2Config& config, V4l2Syscalls* sys);
  ~V4l2Source() override;
  V4l2Source(const V4l2Source&) = delete;
  V4l2Source& operator=(const V4l2Source&) = delete;

  /// Checks the config, opens the device and negotiates (see the class comment). Fails with the reason:
  /// kInvalidArgument for a config value or a device that cannot give what is configured, kUnavailable
  /// for a device that is missing or busy, kIoError for a failed mapping.
  Status open();

  Status start() override;
  void stop() override;
  Status acquire(int timeout_ms, CapturedFrame* frame) override;
  void release(int slot) override;

  [[nodiscard]] CaptureState state() const override { return state_; }
  [[nodiscard]] const CaptureStats& stats() const override { return stats_; }
  [[nodiscard]] int width() const override { return negotiated_.width; }
  [[nodiscard]] int height() const override { return negotiated_.height; }
  [[nodiscard]] int bufferCount() const override { return slot_count_; }
  [[nodiscard]] double frameRate() const override { return negotiated_.fps; }
  [[nodiscard]] const char* name() const override { return "v4l2"; }

  /// What the driver agreed to (format, size, bytesperline, rate, buffers, driver and card names).
  [[nodiscard]] const V4l2Negotiated& negotiated() const { return negotiated_; }
  /// Lines (each ending in '\n') about controls that were not offered or values that were clamped; empty
  /// when everything was set as configured. Written by open() only.
  [[nodiscard]] const std::string& warnings() const { return warnings_; }
  /// Why the source is in kFailed (static storage), or null.
  [[nodiscard]] const char* failureReason() const { return failure_; }

 private:
  struct Slot {
    std::uint8_t* mapped = nullptr;  ///< the driver's buffer, mapped
    std::size_t length = 0;          ///< bytes mapped
    bool queued = false;             ///< owned by the driver
    bool held = false;               ///< handed out, not yet released
    bool orphan = false;             ///< held when the device went away: unmapped on release
  };

  Status openDevice(bool first);
  Status mapBuffers(bool first);
  Status startStreaming();
  void unmapSlot(Slot& slot);
  void closeDevice();
  void deviceLost();
  Status reopenWhenDue(int timeout_ms);
  void requeueFreeSlots();
  Status frameFromBuffer(const v4l2_buffer& buffer, CapturedFrame* frame);
  Status dequeue(short revents, CapturedFrame* frame);
  void restartStreaming();

  V4l2Config config_;
  V4l2Syscalls* sys_;
  int fd_ = -1;
  bool streaming_ = false;  ///< STREAMON issued on fd_
  std::array<Slot, kMaxBuffers> slots_{};
  int slot_count_ = 0;     ///< buffers in use (mapped and cycled)
  int slot_capacity_ = 0;  ///< buffers the converted planes were sized for at open()
  int held_count_ = 0;
  std::vector<std::uint8_t> planes_;  ///< slot_capacity_ converted 8-bit planes (width x height each)
  V4l2Negotiated negotiated_;
  std::string warnings_;
  CaptureState state_ = CaptureState::kClosed;
  CaptureStats stats_;
  const char* failure_ = nullptr;
  std::int64_t last_open_attempt_ns_ = 0;
  std::uint64_t sequence_base_ = 0;  ///< added to the driver's counter (which restarts after a reopen)
  std::uint64_t next_sequence_ = 0;  ///< the sequence the next frame should carry, for gap counting
  bool have_sequence_ = false;
  int consecutive_errors_ = 0;  ///< failed frames in a row (the queue is restarted at a limit)
};

/// Opens the V4L2 device of `config` through `sys` (borrowed; it must outlive the source), negotiating as
/// V4l2Source::open() says. On failure `*source` is left empty and the status names the reason.
Status openV4l2Source(const V4l2Config& config, V4l2Syscalls* sys, std::unique_ptr<V4l2Source>* source);

}  // namespace fidpose::platform
