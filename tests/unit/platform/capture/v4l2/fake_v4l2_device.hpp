// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "platform/capture/v4l2/v4l2_syscalls.hpp"

namespace fidpose::test {

/// One control the fake device offers (VIDIOC_QUERYCTRL / S_CTRL / G_CTRL).
struct FakeControl {
  std::uint32_t id = 0;
  std::uint32_t type = V4L2_CTRL_TYPE_INTEGER;
  std::int32_t minimum = 0;
  std::int32_t maximum = 0;
  std::int32_t step = 1;
  std::int32_t value = 0;  ///< current (starts as the default)
  std::uint32_t flags = 0;
};

/// What the fake device is: its node, formats, discrete sizes, row alignment, rates, buffer limits,
/// controls and capabilities.
struct FakeV4l2Spec {
  std::string path = "/dev/video0";
  std::vector<std::uint32_t> formats{V4L2_PIX_FMT_GREY};
  std::vector<std::pair<int, int>> sizes{{640, 480}, {1280, 960}};
  std::size_t row_alignment = 64;      ///< bytesperline is rounded up to a multiple of this
  std::vector<int> rates_fps{15, 30};  ///< empty: no V4L2_CAP_TIMEPERFRAME
  int min_buffers = 2;
  int max_buffers = 8;
  std::vector<FakeControl> controls;
  std::uint32_t capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  bool monotonic_timestamps = true;
};

/// A capture device emulated at the kernel interface, with the semantics of struct v4l2_* and of videobuf2
/// (the kernel's buffer queue): ENUM_FMT lists the formats, S_FMT picks the nearest size and pads
/// bytesperline, S_FMT and REQBUFS are EBUSY while buffers are allocated or mapped, QBUF/DQBUF keep FIFO
/// order, DQBUF is EAGAIN on the non-blocking descriptor when no frame is done, poll is POLLERR when not
/// streaming. A frame is "captured" into the oldest queued buffer when poll finds none done (the clock
/// advances by one frame interval); with frames stalled, poll times out and advances the clock by the
/// timeout. Its clock is its own (monotonicNs()), so tests do not sleep.
///
/// Faults: an errno on the next DQBUF, a short or corrupt frame, the vb2 queue error state, sequence gaps,
/// and an unplug (every call on an open descriptor ENODEV, poll POLLERR|POLLHUP, open ENOENT) with a
/// re-plug after a number of failed open attempts. Memory handed out by mmap stays valid until unmapped,
/// also across an unplug.
class FakeV4l2Device final : public platform::V4l2Syscalls {
 public:
  /// A plugged-in device as `spec` describes it, its format set to the first format and size.
  explicit FakeV4l2Device(FakeV4l2Spec spec);
  ~FakeV4l2Device() override;

  // The seam (see V4l2Syscalls), with the kernel's semantics described above.

  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  int mmap(std::size_t length, int prot, int flags, int fd, std::int64_t offset, void** addr) override;
  int munmap(void* addr, std::size_t length) override;
  int poll(int fd, short events, int timeout_ms, short* revents) override;
  std::int64_t monotonicNs() override { return clock_ns_; }

  // Faults.
  /// The device disappears (as a USB camera pulled out).
  void unplug();
  /// While unplugged: the next `failures` open attempts fail with ENOENT, the one after finds the device.
  void replugAfterFailedOpens(int failures);
  /// The next VIDIOC_DQBUF fails with `-err` and dequeues nothing.
  void failNextDequeue(int err) { next_dequeue_errno_ = err; }
  /// The next VIDIOC_DQBUF reports buffer `index` (a faulty driver) while it dequeues the one done first.
  void misreportNextIndex(std::uint32_t index) { misreport_index_ = static_cast<std::int64_t>(index); }
  /// The next VIDIOC_DQBUF carries this timestamp (a faulty driver's).
  void stampNextDequeue(std::int64_t tv_sec, std::int64_t tv_usec) {
    forced_stamp_ = true;
    forced_sec_ = tv_sec;
    forced_usec_ = tv_usec;
  }
  /// The next captured frame reports half its size in bytesused.
  void shortNextFrame() { short_next_ = true; }
  /// The next captured frame carries V4L2_BUF_FLAG_ERROR.
  void corruptNextFrame() { corrupt_next_ = true; }
  /// vb2's queue error state: poll POLLERR and DQBUF EIO until VIDIOC_STREAMOFF.
  void setQueueError() { queue_error_ = true; }
  /// No frames arrive (poll times out) while true.
  void stall(bool stalled) { stalled_ = stalled; }
  /// The driver loses `frames` frames before the next one (its sequence jumps).
  void skipFrames(std::uint32_t frames) { sequence_ += frames; }
  /// Lets time pass.
  void advanceClockMs(int ms) { clock_ns_ += static_cast<std::int64_t>(ms) * 1000000; }
  /// The next S_FMT gives this size whatever is asked (a different camera plugged in).
  void forceSize(int width, int height) { forced_size_ = {width, height}; }

  // Inspection: descriptors open, mappings alive, open calls made, the queue's state and the format set.
  [[nodiscard]] int openDescriptors() const { return static_cast<int>(fds_.size()); }
  [[nodiscard]] int mappings() const { return static_cast<int>(mappings_.size()); }
  [[nodiscard]] int openAttempts() const { return open_attempts_; }
  [[nodiscard]] bool streaming() const { return streaming_; }
  [[nodiscard]] bool plugged() const { return plugged_; }
  [[nodiscard]] const v4l2_pix_format& format() const { return format_; }
  [[nodiscard]] int bufferCount() const { return static_cast<int>(buffers_.size()); }
  [[nodiscard]] int queuedBuffers() const { return static_cast<int>(queued_.size()); }
  [[nodiscard]] const std::uint8_t* bufferMemory(int index) const { return buffers_[index].memory; }
  [[nodiscard]] std::size_t bufferLength(int index) const { return buffers_[index].length; }
  [[nodiscard]] const v4l2_fract& timePerFrame() const { return time_per_frame_; }
  /// A control's current value (S_CTRL clamps as the kernel does); -1 when the device has no such control.
  [[nodiscard]] std::int32_t controlValue(std::uint32_t id) const;
  /// The ids written with S_CTRL, in order.
  [[nodiscard]] const std::vector<std::uint32_t>& controlWrites() const { return control_writes_; }
  /// The ioctl requests made, in order (for checking the negotiation sequence).
  [[nodiscard]] const std::vector<unsigned long>& ioctlLog() const { return ioctl_log_; }
  void clearIoctlLog() { ioctl_log_.clear(); }

  /// The 8-bit grey value the fake writes at pixel (x, y) of the frame with driver sequence `sequence`.
  static std::uint8_t patternValue(int x, int y, std::uint32_t sequence);
  /// The value of the padding bytes at the end of each row (never part of the image).
  static constexpr std::uint8_t kPadding = 0xEE;

 private:
  struct Buffer {
    std::uint8_t* memory = nullptr;
    std::size_t length = 0;
    std::uint32_t offset = 0;  ///< mmap cookie
    bool queued = false;
    bool done = false;
    std::uint32_t bytesused = 0;
    std::uint32_t sequence = 0;
    std::uint32_t flags = 0;
    std::int64_t timestamp_ns = 0;
  };
  struct Descriptor {
    int number;
    int generation;
  };
  struct Mapping {
    void* addr;
    std::size_t length;
  };

  int checkFd(int fd) const;
  int setFormat(v4l2_format* fmt);
  int setParm(v4l2_streamparm* parm);
  int getParm(v4l2_streamparm* parm) const;
  int requestBuffers(int fd, v4l2_requestbuffers* request);
  int queryBuffer(const v4l2_buffer& in, v4l2_buffer* out) const;
  int queueBuffer(v4l2_buffer* buffer);
  int dequeueBuffer(v4l2_buffer* buffer);
  int queryControl(v4l2_queryctrl* query) const;
  int setControl(const v4l2_control& control);
  void freeBuffers();
  void streamOff();
  void captureFrame();
  void fillFrame(Buffer& buffer, std::uint32_t sequence) const;
  FakeControl* findControl(std::uint32_t id);
  [[nodiscard]] const FakeControl* findControl(std::uint32_t id) const;

  FakeV4l2Spec spec_;
  std::int64_t clock_ns_ = 1000LL * 1000000000LL;
  bool plugged_ = true;
  int generation_ = 0;
  int replug_after_ = -1;
  int open_attempts_ = 0;
  int next_fd_ = 3;
  std::vector<Descriptor> fds_;
  int owner_fd_ = -1;  ///< the descriptor that allocated the buffers
  v4l2_pix_format format_{};
  v4l2_fract time_per_frame_{1, 30};
  std::vector<Buffer> buffers_;
  std::vector<int> queued_;  ///< indices, oldest first (capacity reserved: no allocation per frame)
  std::vector<int> done_;
  std::vector<std::unique_ptr<std::uint8_t[]>> memory_;  ///< every block ever handed out, kept to the end
  std::vector<Mapping> mappings_;
  bool streaming_ = false;
  std::uint32_t sequence_ = 0;
  int next_dequeue_errno_ = 0;
  std::int64_t misreport_index_ = -1;
  bool forced_stamp_ = false;
  std::int64_t forced_sec_ = 0;
  std::int64_t forced_usec_ = 0;
  bool short_next_ = false;
  bool corrupt_next_ = false;
  bool queue_error_ = false;
  bool stalled_ = false;
  std::pair<int, int> forced_size_{0, 0};
  std::vector<std::uint32_t> control_writes_;
  std::vector<unsigned long> ioctl_log_;
};

/// A spec for one pixel format with the usual sizes (640x480, 1280x960) and rates (15, 30).
FakeV4l2Spec fakeSpecFor(std::uint32_t fourcc);

}  // namespace fidpose::test
