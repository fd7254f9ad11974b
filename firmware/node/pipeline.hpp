// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "core/status.hpp"
#include "firmware/node/frame_ring.hpp"
#include "firmware/node/node_stats.hpp"
#include "platform/capture/frame_source.hpp"

namespace fidpose::node {

/// Times of one frame's hand-over to processing.
struct FrameTimes {
  std::int64_t t_popped_ns = 0;   ///< CLOCK_MONOTONIC when the processing thread took the frame
  std::int64_t cpu_start_ns = 0;  ///< the processing thread's CPU clock then (CLOCK_THREAD_CPUTIME_ID)
};

/// What the processing thread does with a frame: detection, tracking, publication. Frame path: never
/// allocates, never throws, never blocks.
class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  /// Processes one frame; its image is valid until the call returns.
  virtual void process(const platform::CapturedFrame& frame, const FrameTimes& times) = 0;
};

/// Sizes and scheduling of the pipeline.
struct PipelineConfig {
  int ring_frames = 2;           ///< frames waiting between capture and processing (<= buffers - 2)
  int capture_timeout_ms = 20;   ///< longest capture wait: bounds the time to notice a stop request
  int rt_priority = 0;           ///< SCHED_FIFO priority of both threads (0: normal)
  int cpu = -1;                  ///< CPU of the processing thread (-1: any)
  std::uint64_t max_frames = 0;  ///< stop processing after this many frames (0: never)
  /// Sources that do not pace themselves (frameRate() 0: a sim run as fast as possible, a replay) are
  /// read only when the ring has room, so no frame is overwritten; paced sources (cameras) never wait
  /// for processing and the newest frame wins. Set by init() from the source.
  bool pull = false;
};

/// Capture thread -> FrameRing (newest wins, drops counted) -> processing thread. init() allocates
/// everything; start() starts the source and the two threads; stop() joins them and gives every buffer
/// back. Between start() and stop() nothing of the pipeline allocates.
class Pipeline {
 public:
  Pipeline() = default;
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Borrows `source`, `processor` and `stats` (they must outlive the pipeline). kInvalidArgument when
  /// the ring does not fit the source's buffers (ring_frames + 2 > bufferCount()) or a value is out of range.
  Status init(const PipelineConfig& config, platform::FrameSource* source, FrameProcessor* processor,
              NodeStats* stats);
  /// Starts the source, then the capture and processing threads (with the configured scheduling; refused
  /// settings are appended to `warnings` and the threads run normally). Fails when the source does not start.
  Status start(std::string* warnings);
  /// Asks both threads to stop, joins them (within one capture timeout plus the frame in processing),
  /// releases every held frame and stops the source. Safe to call twice.
  void stop();

  /// True once max_frames frames were processed (the processing thread has stopped taking frames).
  [[nodiscard]] bool finished() const { return finished_.load(std::memory_order_acquire); }
  [[nodiscard]] bool running() const { return running_; }

  /// Capture counters, copied by the capture thread after each wait (readable from any thread).
  [[nodiscard]] std::uint64_t framesCaptured() const { return captured_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t captureTimeouts() const { return timeouts_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t captureErrors() const { return errors_.load(std::memory_order_relaxed); }
  /// Received messages the source refused (CaptureStats::refused).
  [[nodiscard]] std::uint64_t captureRefused() const { return refused_.load(std::memory_order_relaxed); }
  /// Dequeued buffers the source did not own (CaptureStats::bad_buffers).
  [[nodiscard]] std::uint64_t captureBadBuffers() const {
    return bad_buffers_.load(std::memory_order_relaxed);
  }
  /// Frames lost: overwritten in the ring, plus those the source reports lost.
  [[nodiscard]] std::uint64_t framesDropped() const;
  [[nodiscard]] std::uint64_t ringDropped() const { return ring_.dropped(); }
  [[nodiscard]] platform::CaptureState captureState() const {
    return static_cast<platform::CaptureState>(state_.load(std::memory_order_relaxed));
  }
  /// Frames processed by this pipeline since start.
  [[nodiscard]] std::uint64_t framesProcessed() const { return processed_.load(std::memory_order_relaxed); }

 private:
  void captureLoop();
  void processLoop();
  void copySourceStats();

  PipelineConfig config_;
  platform::FrameSource* source_ = nullptr;
  FrameProcessor* processor_ = nullptr;
  NodeStats* stats_ = nullptr;
  FrameRing ring_;
  std::thread capture_thread_;
  std::thread process_thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  bool running_ = false;
  std::atomic<std::uint64_t> captured_{0};
  std::atomic<std::uint64_t> timeouts_{0};
  std::atomic<std::uint64_t> errors_{0};
  std::atomic<std::uint64_t> source_lost_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> bad_buffers_{0};
  std::atomic<std::uint64_t> processed_{0};
  std::atomic<std::uint8_t> state_{0};
};

/// CLOCK_THREAD_CPUTIME_ID of the calling thread, nanoseconds.
std::int64_t threadCpuNs();

}  // namespace fidpose::node
