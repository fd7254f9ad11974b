// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/status.hpp"
#include "image/image_view.hpp"

namespace fidpose::platform {

/// Where a frame source stands; reported in health.
enum class CaptureState : std::uint8_t {
  kClosed = 0,     ///< not opened, or stopped
  kStreaming = 1,  ///< delivering frames
  kReopening = 2,  ///< the device went away or failed; trying to open it again
  kFailed = 3,     ///< gave up (a configuration the device can never satisfy)
};

/// A short English name of a capture state ("streaming", ...), static storage.
inline const char* captureStateName(CaptureState state) {
  switch (state) {
    case CaptureState::kClosed: return "closed";
    case CaptureState::kStreaming: return "streaming";
    case CaptureState::kReopening: return "reopening";
    case CaptureState::kFailed: return "failed";
  }
  return "unknown";
}

/// One frame handed out by a FrameSource. The image is a view of the source's own buffer (a driver's mmap
/// buffer, a renderer's output, a received message's copy): valid until the frame is released, and never
/// copied on the way to the detector.
struct CapturedFrame {
  ImageView image;                ///< the 8-bit grey (Y) plane
  std::int64_t t_capture_us = 0;  ///< exposure time stamp, CLOCK_MONOTONIC microseconds (driver's when given)
  std::int64_t t_ready_ns = 0;    ///< CLOCK_MONOTONIC nanoseconds when the frame was handed out
  std::uint64_t sequence = 0;     ///< the source's frame counter (gaps are frames the source lost)
  std::int64_t scene_frame = -1;  ///< sim sources: index of the scene frame rendered (for truth), else -1
  int slot = -1;                  ///< the source's buffer index; give it back with release()
};

/// Counters of a frame source since start().
struct CaptureStats {
  std::uint64_t frames = 0;       ///< frames handed out
  std::uint64_t timeouts = 0;     ///< waits that ended with no frame
  std::uint64_t errors = 0;       ///< failed dequeues, corrupt or short frames (skipped)
  std::uint64_t reopens = 0;      ///< successful reopens after the device went away
  std::uint64_t source_lost = 0;  ///< frames the source itself reports lost (sequence gaps, ...)
  std::uint64_t refused = 0;      ///< received messages refused by the source's checks (lcm; also in errors)
  std::uint64_t bad_buffers = 0;  ///< dequeued buffers the source did not own (v4l2; also in errors)
};

/// A camera or a stand-in for one. Sizes and allocates everything when opened (the constructor or an
/// init() of the concrete class), then hands out frames without allocating.
///
/// Threading: acquire() and release() are called from one thread (the capture thread), so a frame taken
/// by another thread is given back by handing its slot to the capture thread. At most `bufferCount() - 1`
/// frames may be held at once; acquire() fails with kCapacityExceeded when none is free.
///
///     source->start();
///     CapturedFrame f;
///     if (source->acquire(100, &f).ok()) { use(f.image); source->release(f.slot); }
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  /// Starts streaming. Fails with the reason (kIoError, kUnavailable, kInvalidArgument, ...).
  virtual Status start() = 0;
  /// Stops streaming and gives every buffer back; start() may be called again.
  virtual void stop() = 0;
  /// Waits up to `timeout_ms` for the next frame. kTimeout when none came; kUnavailable while the device
  /// is gone (the source tries to reopen it on later calls, state() kReopening); kIoError for a frame that
  /// failed (skipped, counted). Never allocates, never throws.
  virtual Status acquire(int timeout_ms, CapturedFrame* frame) = 0;
  /// Gives a frame's buffer back to the source (a V4L2 buffer is queued again).
  virtual void release(int slot) = 0;

  [[nodiscard]] virtual CaptureState state() const = 0;
  [[nodiscard]] virtual const CaptureStats& stats() const = 0;
  [[nodiscard]] virtual int width() const = 0;   ///< pixels, as negotiated
  [[nodiscard]] virtual int height() const = 0;  ///< pixels, as negotiated
  [[nodiscard]] virtual int bufferCount() const = 0;
  /// Frames per second as negotiated (0 when the source does not pace itself).
  [[nodiscard]] virtual double frameRate() const = 0;
  /// "v4l2", "libcamera", "sim" or "lcm".
  [[nodiscard]] virtual const char* name() const = 0;
};

}  // namespace fidpose::platform
