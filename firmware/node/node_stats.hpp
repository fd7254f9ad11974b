// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/node/latency_histogram.hpp"
#include "platform/thread/pi_mutex.hpp"

namespace fidpose::node {

/// Latency and rate over one statistics window (between two health messages) or over the whole run.
struct StatsWindow {
  std::uint64_t frames = 0;          ///< frames processed in the window
  double seconds = 0.0;              ///< length of the window
  double fps = 0.0;                  ///< frames / seconds
  std::int64_t latency_p50_us = -1;  ///< capture to publication, -1 when no frame
  std::int64_t latency_p99_us = -1;
  std::int64_t latency_max_us = -1;
  double cpu_us_per_frame = 0.0;  ///< processing thread CPU time per frame (whole run only)
};

/// Counters and timing histograms of the node. The processing thread records a frame with a short lock
/// (a histogram increment; a priority-inheritance mutex); the health timer takes the window once a second.
/// No allocation.
class NodeStats {
 public:
  /// Starts the run's clock at `t_ns` (CLOCK_MONOTONIC).
  void start(std::int64_t t_ns);
  /// Frame path: one processed frame's latency (capture to publication) and CPU time, microseconds.
  void recordFrame(std::int64_t latency_us, std::int64_t cpu_us);
  /// The window since the previous call (or start) at time `t_ns`; starts a new window.
  StatsWindow takeWindow(std::int64_t t_ns);
  /// The whole run up to `t_ns`.
  StatsWindow runSummary(std::int64_t t_ns) const;

  std::atomic<std::uint64_t> frames_processed{0};
  std::atomic<std::uint64_t> poses_ok{0};
  std::atomic<std::uint64_t> markers_dropped{0};     ///< left out of detections_t
  std::atomic<std::uint64_t> capacity_overflows{0};  ///< candidates, markers, window states dropped
  std::atomic<std::uint64_t> map_uploads_accepted{0};
  std::atomic<std::uint64_t> map_uploads_rejected{0};
  std::atomic<std::int32_t> map_version{0};
  std::atomic<std::int32_t> map_markers{0};
  std::atomic<std::uint64_t> frames_restamped{0};  ///< capture stamps outside the window, replaced
  std::atomic<std::uint64_t> tracker_resets{0};    ///< frames not after the tracker's newest: reset, taken

  /// The lock of the histograms (for the tests: it must be priority-inheriting).
  [[nodiscard]] const platform::PiMutex& mutex() const { return mutex_; }

 private:
  // Taken by the real-time processing thread and the main thread: priority inheritance, so the main thread
  // holding it cannot be held off by a thread of middle priority while the processing thread waits.
  mutable platform::PiMutex mutex_;
  LatencyHistogram window_;
  LatencyHistogram total_;
  std::int64_t start_ns_ = 0;
  std::int64_t window_start_ns_ = 0;
  std::int64_t cpu_total_us_ = 0;
};

}  // namespace fidpose::node
