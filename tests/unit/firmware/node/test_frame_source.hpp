// SPDX-License-Identifier: Apache-2.0
#pragma once

// A FrameSource for the node's tests: `buffers` prerendered grey images handed out in turn, either as fast
// as asked or paced at a frame rate, with bookkeeping of the slots held (to check the hand-over protocol).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "platform/capture/frame_source.hpp"
#include "platform/clock/monotonic_clock.hpp"

namespace fidpose::test {

class TestFrameSource : public platform::FrameSource {
 public:
  TestFrameSource(int width, int height, int buffers, double fps)
      : width_(width),
        height_(height),
        buffers_(buffers),
        fps_(fps),
        pixels_(static_cast<std::size_t>(width * height * buffers)),
        held_(static_cast<std::size_t>(buffers)) {
    for (std::size_t i = 0; i < pixels_.size(); ++i) pixels_[i] = static_cast<std::uint8_t>(i * 7u);
  }

  Status start() override {
    state_ = platform::CaptureState::kStreaming;
    next_ns_ = platform::monotonicNs();
    return Status::success();
  }
  void stop() override { state_ = platform::CaptureState::kClosed; }

  Status acquire(int timeout_ms, platform::CapturedFrame* frame) override {
    if (state_ != platform::CaptureState::kStreaming)
      return Status::failure(StatusCode::kUnavailable, "stopped");
    if (fps_ > 0.0) {
      const std::int64_t now = platform::monotonicNs();
      const std::int64_t wait_ns = next_ns_ - now;
      if (wait_ns > static_cast<std::int64_t>(timeout_ms) * 1'000'000) {
        std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
        ++stats_.timeouts;
        return Status::failure(StatusCode::kTimeout, "no frame");
      }
      if (wait_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
      next_ns_ += static_cast<std::int64_t>(1e9 / fps_);
    }
    int slot = -1;
    for (int k = 0; k < buffers_; ++k) {
      const int s = (next_slot_ + k) % buffers_;
      if (!held_[static_cast<std::size_t>(s)]) {
        slot = s;
        break;
      }
    }
    held_count_ += 1;
    if (slot < 0 || held_count_ > buffers_ - 1) {
      held_count_ -= 1;
      ++over_capacity_;
      return Status::failure(StatusCode::kCapacityExceeded, "no free buffer");
    }
    if (held_count_ > max_held_) max_held_ = held_count_;
    held_[static_cast<std::size_t>(slot)] = true;
    next_slot_ = (slot + 1) % buffers_;
    frame->image = ImageView{pixels_.data() + static_cast<std::size_t>(slot * width_ * height_), width_,
                             height_, width_};
    const std::int64_t now = platform::monotonicNs();
    frame->t_capture_us = now / 1000;
    frame->t_ready_ns = now;
    frame->sequence = sequence_++;
    frame->slot = slot;
    ++stats_.frames;
    return Status::success();
  }

  void release(int slot) override {
    if (slot < 0 || slot >= buffers_ || !held_[static_cast<std::size_t>(slot)]) {
      ++bad_releases_;
      return;
    }
    held_[static_cast<std::size_t>(slot)] = false;
    --held_count_;
  }

  [[nodiscard]] platform::CaptureState state() const override { return state_; }
  [[nodiscard]] const platform::CaptureStats& stats() const override { return stats_; }
  [[nodiscard]] int width() const override { return width_; }
  [[nodiscard]] int height() const override { return height_; }
  [[nodiscard]] int bufferCount() const override { return buffers_; }
  [[nodiscard]] double frameRate() const override { return fps_; }
  [[nodiscard]] const char* name() const override { return "test"; }

  int held() const { return held_count_; }
  int maxHeld() const { return max_held_; }
  int badReleases() const { return bad_releases_; }
  int overCapacity() const { return over_capacity_; }

 private:
  int width_, height_, buffers_;
  double fps_;
  std::vector<std::uint8_t> pixels_;
  std::vector<bool> held_;
  int held_count_ = 0;
  int max_held_ = 0;
  int bad_releases_ = 0;
  int over_capacity_ = 0;
  int next_slot_ = 0;
  std::uint64_t sequence_ = 0;
  std::int64_t next_ns_ = 0;
  platform::CaptureState state_ = platform::CaptureState::kClosed;
  platform::CaptureStats stats_;
};

}  // namespace fidpose::test
