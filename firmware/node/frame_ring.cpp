// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/frame_ring.hpp"

#include <chrono>

namespace fidpose::node {

namespace {
constexpr int kMaxRingFrames = 64;
}

Status FrameRing::init(int capacity) {
  if (capacity < 1 || capacity > kMaxRingFrames) {
    return Status::failure(StatusCode::kInvalidArgument, "frame ring capacity outside 1..64");
  }
  frames_ = std::make_unique<platform::CapturedFrame[]>(static_cast<std::size_t>(capacity));
  // A slot can be returned only after it was waiting and then processed: at most every waiting frame
  // plus the one in processing.
  returned_capacity_ = capacity + 2;
  returned_ = std::make_unique<int[]>(static_cast<std::size_t>(returned_capacity_));
  capacity_ = capacity;
  head_ = count_ = returned_head_ = returned_count_ = 0;
  closed_ = false;
  dropped_ = 0;
  pushed_ = 0;
  return Status::success();
}

bool FrameRing::removeOldestLocked(platform::CapturedFrame* out) {
  if (count_ == 0) return false;
  *out = frames_[static_cast<std::size_t>(head_)];
  head_ = (head_ + 1) % capacity_;
  --count_;
  return true;
}

bool FrameRing::evictIfFull(platform::CapturedFrame* evicted) {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  if (count_ < capacity_) return false;
  removeOldestLocked(evicted);
  dropped_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

bool FrameRing::push(const platform::CapturedFrame& frame, platform::CapturedFrame* evicted) {
  bool did_evict = false;
  {
    const std::lock_guard<platform::PiMutex> lock(mutex_);
    if (count_ == capacity_) {
      removeOldestLocked(evicted);
      dropped_.fetch_add(1, std::memory_order_relaxed);
      did_evict = true;
    }
    frames_[static_cast<std::size_t>((head_ + count_) % capacity_)] = frame;
    ++count_;
    pushed_.fetch_add(1, std::memory_order_relaxed);
  }
  ready_.notifyOne();
  return did_evict;
}

bool FrameRing::takeReturned(int* slot) {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  if (returned_count_ == 0) return false;
  *slot = returned_[static_cast<std::size_t>(returned_head_)];
  returned_head_ = (returned_head_ + 1) % returned_capacity_;
  --returned_count_;
  return true;
}

bool FrameRing::pop(int timeout_ms, platform::CapturedFrame* frame) {
  bool got = false;
  {
    std::unique_lock<platform::PiMutex> lock(mutex_);
    if (!ready_.waitFor(lock, timeout_ms, [this] { return closed_ || count_ > 0; })) {
      return false;
    }
    if (closed_) return false;
    got = removeOldestLocked(frame);
  }
  space_.notifyOne();
  return got;
}

bool FrameRing::waitForSpace(int timeout_ms) {
  std::unique_lock<platform::PiMutex> lock(mutex_);
  const bool woke = space_.waitFor(lock, timeout_ms, [this] { return closed_ || count_ < capacity_; });
  return woke && !closed_;
}

void FrameRing::giveBack(int slot) {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  // Cannot overflow while the capture thread respects the hand-over protocol; a slot beyond it would be a
  // bug, and losing it (the source keeps the buffer) is safer than overwriting another.
  if (returned_count_ == returned_capacity_) return;
  returned_[static_cast<std::size_t>((returned_head_ + returned_count_) % returned_capacity_)] = slot;
  ++returned_count_;
}

void FrameRing::close() {
  {
    const std::lock_guard<platform::PiMutex> lock(mutex_);
    closed_ = true;
  }
  ready_.notifyAll();
  space_.notifyAll();
}

void FrameRing::reopen() {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  closed_ = false;
}

bool FrameRing::drainWaiting(platform::CapturedFrame* frame) {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  return removeOldestLocked(frame);
}

int FrameRing::waiting() const {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  return count_;
}

}  // namespace fidpose::node
