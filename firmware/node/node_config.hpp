// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/parse_error.hpp"
#include "detect/detector.hpp"
#include "firmware/map/map_manager.hpp"
#include "platform/capture/capture_config.hpp"
#include "track/tracker.hpp"

namespace fidpose::node {

/// Which frame source the node opens.
enum class CameraBackend : std::uint8_t { kV4l2, kLibcamera, kSim, kLcm };

/// The name of a backend as the config spells it ("v4l2", "libcamera", "sim", "lcm").
const char* cameraBackendName(CameraBackend backend);

/// camera: the chosen backend and the settings of each (only the chosen one's section is read).
struct CameraSection {
  CameraBackend backend = CameraBackend::kSim;
  platform::V4l2Config v4l2;
  platform::LibcameraConfig libcamera;
  platform::SimSourceConfig sim;
  platform::LcmImageSourceConfig lcm;
};

/// detector: the detector's tuning and capacities.
struct DetectorSection {
  DetectorParams params;  ///< dictionaries, dot markers; the rest at its defaults
  int max_candidates = 1024;
  int max_markers = 64;  ///< decoded markers per frame (more are dropped and counted)
};

/// lcm: the transport.
struct LcmSection {
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string prefix;  ///< channel prefix ("" for DESIGN.md's names)
};

/// pipeline: threads, ring, real-time settings and publication rates.
struct PipelineSection {
  int ring_frames = 2;    ///< frames waiting between capture and processing (the oldest is overwritten)
  int rt_priority = 0;    ///< SCHED_FIFO priority of capture and processing (0: normal scheduling), 1..99
  int cpu = -1;           ///< CPU to pin the processing thread to (-1: any)
  bool mlockall = false;  ///< lock all memory (mlockall(MCL_CURRENT | MCL_FUTURE)) at start
  double health_period_s = 1.0;     ///< seconds between health_t messages
  double thumbnail_period_s = 0.0;  ///< seconds between image_t thumbnails (0: none)
  int thumbnail_scale = 4;          ///< integer downscale factor of the thumbnails
  bool publish_detections = true;   ///< publish detections_t every frame
  /// A capture stamp earlier than the receive time by more than this (ms), or later by more than
  /// timestamp_window_future_ms, is replaced by the receive time (counted in health's frames_restamped).
  /// Applies to the backends stamping on CLOCK_MONOTONIC (v4l2, libcamera, lcm), not to sim.
  int timestamp_window_past_ms = 1000;
  int timestamp_window_future_ms = 10;
};

/// Everything the node is built from: one struct, filled by parseNodeConfig, read by the composition root.
/// Paths are absolute or relative to the working directory (relative ones in the file are resolved
/// against the config file's folder).
struct NodeConfig {
  CameraSection camera;
  std::string calibration_path;  ///< camera calibration file; "" only with the sim backend
  DetectorSection detector;
  MapManagerConfig map;  ///< initial_map_path "" only with the sim backend; key_path "" refuses uploads
  LcmSection lcm;
  TrackerConfig tracking;
  PipelineSection pipeline;

  /// Buffers of the chosen backend's section (camera.<backend>.buffers).
  [[nodiscard]] int captureBuffers() const;
};

/// Parses the node's YAML config (schema in firmware/README.md) with the text module (text/yaml.hpp,
/// text/fields.hpp). `base_dir` is the folder relative paths are resolved against ("" leaves them as they
/// are). Every key is known and every value range-checked: on failure returns the first ParseError (its
/// key path, line and column, its message one line such as "camera.v4l2.width: must be an integer in
/// [16, 8192], not '9000' (line 4, column 10)") and leaves `config` unchanged. Init-time (allocates).
ParseError parseNodeConfig(std::string_view text, const std::string& base_dir, NodeConfig* config);

/// Reads and parses the config file `path` (relative paths against its folder). As the other file loaders
/// (platform::loadCameraCalibration): false with `error` one line naming the file, and the ParseError's
/// message when the text does not parse.
bool loadNodeConfig(const std::string& path, NodeConfig* config, std::string* error);

}  // namespace fidpose::node
