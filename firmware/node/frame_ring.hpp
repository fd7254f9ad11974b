// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "core/status.hpp"
#include "platform/capture/frame_source.hpp"
#include "platform/thread/pi_mutex.hpp"

namespace fidpose::node {

/// The bounded hand-over between the capture thread and the processing thread: a FIFO of at most
/// capacity() captured frames (views of the source's buffers) and a return queue of the slots the
/// processing thread is done with. When processing falls behind, the newest frame wins: the capture
/// thread evicts the oldest waiting frame (counted as a drop) and gives its buffer back to the source.
///
/// Only the capture thread touches the frame source: it releases evicted frames itself and the slots the
/// processing thread returns (takeReturned). Storage is allocated by init(); after that nothing allocates,
/// and the lock (priority inheritance) is held only for a few index updates.
///
///     capture thread                             processing thread
///     ring.evictIfFull(&old)   -> release        ring.pop(timeout, &frame)
///     ring.takeReturned(&slot) -> release        ... process frame ...
///     source.acquire(&frame);  ring.push(frame)  ring.giveBack(frame.slot)
class FrameRing {
 public:
  /// Allocates room for `capacity` waiting frames (1..64) and as many returned slots as can be held.
  Status init(int capacity);

  /// Capture side: when the ring is full, removes the oldest waiting frame into `evicted` (counted as
  /// dropped) and returns true; the caller releases it. Call before acquiring the next frame, so that the
  /// frames held never exceed capacity() + 1 (waiting and processing) plus the one being acquired.
  bool evictIfFull(platform::CapturedFrame* evicted);
  /// Capture side: appends a frame and wakes the processing thread. When the ring is full (evictIfFull not
  /// called), the oldest waiting frame is moved into `evicted` and true is returned, as evictIfFull.
  bool push(const platform::CapturedFrame& frame, platform::CapturedFrame* evicted);
  /// Capture side, for sources that do not pace themselves: waits up to `timeout_ms` until a frame can be
  /// pushed without evicting one (true then), so that such a source is read as fast as frames are
  /// processed rather than overwritten. False on timeout or when closed.
  bool waitForSpace(int timeout_ms);
  /// Capture side: one slot given back by the processing thread, if any.
  bool takeReturned(int* slot);

  /// Processing side: waits up to `timeout_ms` for the oldest waiting frame. False on timeout or when
  /// the ring is closed.
  bool pop(int timeout_ms, platform::CapturedFrame* frame);
  /// Processing side: hands a processed frame's slot back to the capture thread.
  void giveBack(int slot);

  /// Wakes a waiting pop() and makes every later pop() fail; push() still works (for shutdown).
  void close();
  /// Reopens a closed ring (start again after a stop).
  void reopen();
  /// Capture side, after the processing thread stopped: the next waiting frame, for release at shutdown.
  bool drainWaiting(platform::CapturedFrame* frame);

  [[nodiscard]] int capacity() const { return capacity_; }
  /// Frames waiting now.
  [[nodiscard]] int waiting() const;
  /// Frames evicted since init (the newest won).
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  /// Frames pushed since init.
  [[nodiscard]] std::uint64_t pushed() const { return pushed_.load(std::memory_order_relaxed); }

 private:
  bool removeOldestLocked(platform::CapturedFrame* out);

  std::unique_ptr<platform::CapturedFrame[]> frames_;
  std::unique_ptr<int[]> returned_;
  int capacity_ = 0;
  int returned_capacity_ = 0;
  int head_ = 0;  // oldest waiting frame
  int count_ = 0;
  int returned_head_ = 0;
  int returned_count_ = 0;
  bool closed_ = false;
  // Shared by the capture and the processing thread (both real-time when configured): priority inheritance.
  mutable platform::PiMutex mutex_;
  platform::PiConditionVariable ready_;
  platform::PiConditionVariable space_;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> pushed_{0};
};

}  // namespace fidpose::node
