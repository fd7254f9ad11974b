// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/pipeline.hpp"

#include <pthread.h>

#include <chrono>
#include <ctime>

#include "core/time_arith.hpp"
#include "firmware/node/realtime.hpp"
#include "platform/clock/monotonic_clock.hpp"

namespace fidpose::node {

std::int64_t threadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

Pipeline::~Pipeline() { stop(); }

Status Pipeline::init(const PipelineConfig& config, platform::FrameSource* source, FrameProcessor* processor,
                      NodeStats* stats) {
  if (source == nullptr || processor == nullptr || stats == nullptr) {
    return Status::failure(StatusCode::kInvalidArgument, "pipeline needs a source, a processor and stats");
  }
  if (running_) return Status::failure(StatusCode::kInvalidArgument, "pipeline is running");
  if (config.ring_frames < 1 || config.ring_frames + 2 > source->bufferCount()) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "pipeline.ring_frames must be in 1..(capture buffers - 2)");
  }
  if (config.capture_timeout_ms < 1 || config.capture_timeout_ms > 1000) {
    return Status::failure(StatusCode::kInvalidArgument, "capture timeout outside 1..1000 ms");
  }
  const Status ring = ring_.init(config.ring_frames);
  if (!ring.ok()) return ring;
  config_ = config;
  config_.pull = !(source->frameRate() > 0.0);
  source_ = source;
  processor_ = processor;
  stats_ = stats;
  return Status::success();
}

Status Pipeline::start(std::string* warnings) {
  if (source_ == nullptr) return Status::failure(StatusCode::kInvalidArgument, "pipeline not initialised");
  if (running_) return Status::success();
  const Status started = source_->start();
  if (!started.ok()) return started;
  stop_ = false;
  finished_ = false;
  processed_ = 0;
  ring_.reopen();
  copySourceStats();
  running_ = true;
  capture_thread_ = std::thread([this] { captureLoop(); });
  process_thread_ = std::thread([this] { processLoop(); });
  applyThreadScheduling(capture_thread_.native_handle(), "capture", config_.rt_priority, -1, warnings);
  applyThreadScheduling(process_thread_.native_handle(), "processing", config_.rt_priority, config_.cpu,
                        warnings);
  return Status::success();
}

void Pipeline::stop() {
  if (!running_) return;
  stop_.store(true, std::memory_order_release);
  ring_.close();
  if (process_thread_.joinable()) process_thread_.join();
  if (capture_thread_.joinable()) capture_thread_.join();
  // Both threads are gone: this thread now owns the source.
  int slot = -1;
  while (ring_.takeReturned(&slot)) source_->release(slot);
  platform::CapturedFrame frame;
  while (ring_.drainWaiting(&frame)) source_->release(frame.slot);
  source_->stop();
  copySourceStats();
  running_ = false;
}

std::uint64_t Pipeline::framesDropped() const {
  return ring_.dropped() + source_lost_.load(std::memory_order_relaxed);
}

void Pipeline::copySourceStats() {
  const platform::CaptureStats& s = source_->stats();
  captured_.store(s.frames, std::memory_order_relaxed);
  timeouts_.store(s.timeouts, std::memory_order_relaxed);
  errors_.store(s.errors, std::memory_order_relaxed);
  source_lost_.store(s.source_lost, std::memory_order_relaxed);
  refused_.store(s.refused, std::memory_order_relaxed);
  bad_buffers_.store(s.bad_buffers, std::memory_order_relaxed);
  state_.store(static_cast<std::uint8_t>(source_->state()), std::memory_order_relaxed);
}

void Pipeline::captureLoop() {
  while (!stop_.load(std::memory_order_acquire)) {
    // Evict first, then take the returned slots: a slot the processing thread returns after this drain
    // comes from a frame counted as waiting or processing here, so at most ring_frames frames are held
    // when the next one is acquired.
    platform::CapturedFrame evicted;
    if (config_.pull && !ring_.waitForSpace(config_.capture_timeout_ms)) {
      int returned = -1;
      while (ring_.takeReturned(&returned)) source_->release(returned);
      continue;
    }
    if (ring_.evictIfFull(&evicted)) source_->release(evicted.slot);
    int slot = -1;
    while (ring_.takeReturned(&slot)) source_->release(slot);

    platform::CapturedFrame frame;
    const Status got = source_->acquire(config_.capture_timeout_ms, &frame);
    if (got.ok()) {
      if (ring_.push(frame, &evicted)) source_->release(evicted.slot);
    } else if (got.code != StatusCode::kTimeout) {
      // A failed frame, a device gone or no free buffer: wait as long as a timeout before trying again
      // so that a source failing at once does not spin.
      std::this_thread::sleep_for(std::chrono::milliseconds(config_.capture_timeout_ms));
    }
    copySourceStats();
  }
}

void Pipeline::processLoop() {
  std::uint64_t processed = 0;
  while (!stop_.load(std::memory_order_acquire)) {
    platform::CapturedFrame frame;
    if (!ring_.pop(config_.capture_timeout_ms, &frame)) continue;
    FrameTimes times;
    times.t_popped_ns = platform::monotonicNs();
    times.cpu_start_ns = threadCpuNs();
    processor_->process(frame, times);
    ring_.giveBack(frame.slot);
    // From the frame being handed out by the source (CLOCK_MONOTONIC on every backend; a sim source's
    // capture stamp follows its scene clock) to its messages being published.
    const std::int64_t latency_us = saturatingSub(platform::monotonicNs(), frame.t_ready_ns) / 1000;
    stats_->recordFrame(latency_us, (threadCpuNs() - times.cpu_start_ns) / 1000);
    processed_.store(++processed, std::memory_order_relaxed);
    if (config_.max_frames > 0 && processed >= config_.max_frames) {
      finished_.store(true, std::memory_order_release);
      break;
    }
  }
}

}  // namespace fidpose::node
