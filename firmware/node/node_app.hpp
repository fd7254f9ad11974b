// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "camera/camera_model.hpp"
#include "detect/detector.hpp"
#include "fidpose/health_t.hpp"
#include "firmware/map/map_manager.hpp"
#include "firmware/node/lcm_link.hpp"
#include "firmware/node/node_config.hpp"
#include "firmware/node/node_stats.hpp"
#include "firmware/node/pipeline.hpp"
#include "firmware/node/pose_processor.hpp"
#include "map/marker_map.hpp"
#include "platform/capture/frame_source.hpp"
#include "track/tracker.hpp"

namespace fidpose::platform {
class V4l2Syscalls;
}

namespace fidpose::node {

/// The composition root of fidpose-node: builds every part from the config at init (the one place where
/// capacities meet), then runs the pipeline, the map upload receive thread and the health timer.
///
///     NodeApp app;
///     std::string error;
///     if (!app.init(config, &error)) { print(error); return 1; }
///     app.start(&warnings);
///     while (!stop) { app.tick(now); wait(...); }
///     app.stop();
class NodeApp {
 public:
  NodeApp();
  ~NodeApp();
  NodeApp(const NodeApp&) = delete;
  NodeApp& operator=(const NodeApp&) = delete;

  /// Tests: the kernel interface the V4L2 backend opens its device through (borrowed; it must outlive the
  /// app), instead of the real one. Call before init().
  void setV4l2Syscalls(platform::V4l2Syscalls* sys) { v4l2_syscalls_ = sys; }
  /// Opens the camera, reads calibration and map, sizes detector, tracker, messages and LCM. False with
  /// a one-line error naming what failed (the config key, the file, the device).
  bool init(const NodeConfig& config, std::uint64_t max_frames, std::string* error);
  /// Applies mlockall, starts the pipeline and the receive thread; refused real-time settings are
  /// appended to `warnings`. False with a one-line error when the camera does not start.
  bool start(std::string* warnings, std::string* error);
  /// Main thread: publishes health when its period has passed. Call at least every few tens of ms.
  void tick(std::int64_t now_ns);
  /// Stops the receive thread and the pipeline (within one capture timeout); safe to call twice.
  void stop();

  /// True once --frames N frames were processed.
  [[nodiscard]] bool finished() const { return pipeline_.finished(); }
  /// "backend sim 640x480 @ 30 fps, map version 3 (12 markers), channels FIDPOSE_POSE ..."
  [[nodiscard]] std::string startLine() const;
  /// "frames N drops D fps F latency_p50_us A latency_p99_us B cpu_us_per_frame C" for benchmarks.
  [[nodiscard]] std::string summaryLine(std::int64_t now_ns) const;
  /// Warnings gathered at init (uploads refused without a key, ...), one per line.
  [[nodiscard]] const std::string& initWarnings() const { return init_warnings_; }
  /// The capture timeout the pipeline uses (bounds the time to stop), milliseconds.
  [[nodiscard]] int captureTimeoutMs() const { return pipeline_config_.capture_timeout_ms; }
  [[nodiscard]] const NodeStats& stats() const { return stats_; }
  /// Messages that could not be encoded or sent since init.
  [[nodiscard]] std::uint64_t publishFailures() const { return link_.publishFailures(); }
  [[nodiscard]] const Pipeline& pipeline() const { return pipeline_; }

 private:
  bool openCamera(std::string* error);
  bool openMap(std::string* error);
  void receiveLoop();
  void publishHealth(std::int64_t now_ns);
  PendingMapHook pendingHook();
  static void onUpload(std::span<const std::uint8_t> bytes, void* user);

  NodeConfig config_;
  std::unique_ptr<platform::FrameSource> source_;
  platform::V4l2Syscalls* v4l2_syscalls_ = nullptr;
  CameraModel camera_;
  MarkerMap map_;
  std::int32_t map_version_ = 0;
  std::unique_ptr<MapManager> map_manager_;
  bool uploads_enabled_ = false;
  Detector detector_;
  Tracker tracker_;
  LcmLink link_;
  NodeStats stats_;
  PoseProcessor processor_;
  PipelineConfig pipeline_config_;
  Pipeline pipeline_;
  std::thread receive_thread_;
  std::atomic<bool> stop_receive_{false};
  health_t health_{};
  map_ack_t ack_{};
  std::int64_t start_ns_ = 0;
  std::int64_t next_health_ns_ = 0;
  std::string init_warnings_;
  bool started_ = false;
};

}  // namespace fidpose::node
