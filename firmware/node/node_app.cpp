// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/node_app.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "firmware/node/messages.hpp"
#include "firmware/node/realtime.hpp"
#include "map/map_yaml.hpp"
#include "platform/capture/capture_config.hpp"
#if FIDPOSE_NODE_HAS_V4L2
#include "platform/capture/v4l2/v4l2_source.hpp"
#endif
#include "platform/clock/monotonic_clock.hpp"
#include "platform/files/camera_calibration_file.hpp"
#include "platform/files/text_file.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"

namespace fidpose::node {

namespace {

std::string statusText(const Status& s) {
  std::string text = statusMessage(s.code);
  if (s.detail != nullptr) text += std::string(": ") + s.detail;
  return text;
}

// Map uploads LCM holds for the receive thread before it drops more: each may be
// maxUploadBytes(map.max_markers) long, and one is handled at a time.
constexpr int kUploadQueueMessages = 2;

// The longest capture wait: one frame period (so a stop is seen within one), between 5 and 100 ms.
int captureTimeoutForFps(double fps) {
  if (!(fps > 0.0)) return 20;
  // Clamped before the cast: a driver's rate of 1 frame in 2^32 s is 4e12 ms, beyond int.
  return static_cast<int>(std::clamp(std::ceil(1000.0 / fps), 5.0, 100.0));
}

}  // namespace

NodeApp::NodeApp() = default;
NodeApp::~NodeApp() { stop(); }

bool NodeApp::openCamera(std::string* error) {
  const char* backend = cameraBackendName(config_.camera.backend);
  Status s;
  switch (config_.camera.backend) {
    case CameraBackend::kSim: {
#if FIDPOSE_NODE_HAS_SIM
      platform::SimSceneInfo info;
      info.map = &map_;
      s = platform::openSimSource(config_.camera.sim, &source_, &info);
      if (s.ok()) camera_ = info.camera;
#else
      s = Status::failure(StatusCode::kUnavailable, "this build has no sim backend");
#endif
      break;
    }
    case CameraBackend::kV4l2:
#if FIDPOSE_NODE_HAS_V4L2
      if (v4l2_syscalls_ != nullptr) {
        std::unique_ptr<platform::V4l2Source> v4l2;
        s = platform::openV4l2Source(config_.camera.v4l2, v4l2_syscalls_, &v4l2);
        source_ = std::move(v4l2);
      } else {
        s = platform::openV4l2Source(config_.camera.v4l2, &source_);
      }
#else
      s = Status::failure(StatusCode::kUnavailable, "this build has no V4L2 backend");
#endif
      break;
    case CameraBackend::kLibcamera:
#if FIDPOSE_NODE_HAS_LIBCAMERA
      s = platform::openLibcameraSource(config_.camera.libcamera, &source_);
#else
      s = Status::failure(StatusCode::kUnavailable,
                          "this build has no libcamera backend (libcamera-dev absent)");
#endif
      break;
    case CameraBackend::kLcm: {
#if FIDPOSE_NODE_HAS_LCM_IMAGE
      platform::LcmImageSourceConfig lcm = config_.camera.lcm;
      if (lcm.lcm_url.empty()) lcm.lcm_url = config_.lcm.url;
      s = platform::openLcmImageSource(lcm, &source_);
#else
      s = Status::failure(StatusCode::kUnavailable, "this build has no LCM image backend");
#endif
      break;
    }
  }
  if (!s.ok() || source_ == nullptr) {
    std::string which;
    if (config_.camera.backend == CameraBackend::kV4l2) which = " " + config_.camera.v4l2.device;
    if (config_.camera.backend == CameraBackend::kSim && !config_.camera.sim.scene_path.empty()) {
      which = " " + config_.camera.sim.scene_path;
    }
    *error =
        std::string("camera.backend ") + backend + ": cannot open the camera" + which + ": " + statusText(s);
    return false;
  }
  if (config_.camera.backend != CameraBackend::kSim) {
    CameraCalibration calibration;
    std::string calibration_error;
    CalibrationOptions options;
    if (config_.camera.backend != CameraBackend::kLcm) {
      options.image_width = source_->width();
      options.image_height = source_->height();
    }
    if (!platform::loadCameraCalibration(config_.calibration_path, &calibration, &calibration_error,
                                         options)) {
      *error = "calibration: " + calibration_error;
      return false;
    }
    camera_ = calibration.camera;
    if (config_.camera.backend != CameraBackend::kLcm &&
        (camera_.width() != source_->width() || camera_.height() != source_->height())) {
      *error = "calibration: '" + config_.calibration_path + "' is for " + std::to_string(camera_.width()) +
               "x" + std::to_string(camera_.height()) + " but the camera delivers " +
               std::to_string(source_->width()) + "x" + std::to_string(source_->height());
      return false;
    }
  }
  return true;
}

bool NodeApp::openMap(std::string* error) {
  const bool scene_map =
      config_.camera.backend == CameraBackend::kSim && config_.map.initial_map_path.empty();
  // The map manager is always there: with no key it reads none and refuses (and counts) every upload.
  uploads_enabled_ = true;
  if (config_.map.key_path.empty() && config_.map.next_key_path.empty()) {
    init_warnings_ += "warning: map.key is empty: no key is read, map uploads are refused\n";
  }
  map_manager_ = std::make_unique<MapManager>();
  MarkerMap loaded;
  if (!loaded.init(config_.map.max_markers).ok()) {
    *error = "map.max_markers: cannot allocate the map";
    return false;
  }
  std::int32_t version = 0;
  const Status s = map_manager_->init(config_.map, &loaded, &version);
  if (!s.ok()) {
    const std::string why =
        map_manager_->lastError().empty() ? statusText(s) : std::string(map_manager_->lastError());
    // With uploads on, a store that is missing or unusable stops every backend's start (sim too): a node
    // must not take uploads, or run a map, without its replay floors.
    *error = why;
    return false;
  }
  for (std::string_view rest = map_manager_->warning(); !rest.empty();) {
    const std::size_t end = rest.find('\n');
    init_warnings_ += "warning: " + std::string(rest.substr(0, end)) + "\n";
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
  }
  if (scene_map && loaded.empty()) {
    // Nothing stored yet: the scene's map until an upload is accepted.
    map_version_ = static_cast<std::int32_t>(map_.version());
    return true;
  }
  map_.swap(loaded);
  map_version_ = version;
  return true;
}

bool NodeApp::init(const NodeConfig& config, std::uint64_t max_frames, std::string* error) {
  config_ = config;
  if (!map_.init(config_.map.max_markers).ok()) {
    *error = "map.max_markers: cannot allocate the map";
    return false;
  }
  if (!openCamera(error) || !openMap(error)) return false;

  DetectorLimits limits;
  limits.max_width = std::max(
      source_->width(), config_.camera.backend == CameraBackend::kLcm ? config_.camera.lcm.max_width : 0);
  limits.max_height = std::max(
      source_->height(), config_.camera.backend == CameraBackend::kLcm ? config_.camera.lcm.max_height : 0);
  limits.max_candidates = config_.detector.max_candidates;
  limits.max_markers = config_.detector.max_markers;
  Status s = detector_.init(limits, config_.detector.params, &platform::monotonicNs);
  if (!s.ok()) {
    *error = "detector: " + statusText(s);
    return false;
  }
  if (config_.camera.backend != CameraBackend::kLcm) {
    s = detector_.setCamera(camera_);
    if (!s.ok()) {
      *error = "calibration: the detector refuses the camera: " + statusText(s);
      return false;
    }
  }
  s = tracker_.init(config_.tracking, camera_, map_);
  if (!s.ok()) {
    *error = "tracking: " + statusText(s);
    return false;
  }
  platform::ChannelNames channels;
  s = platform::makeChannelNames(config_.lcm.prefix, &channels);
  if (!s.ok()) {
    *error = "lcm.prefix: " + statusText(s);
    return false;
  }
  const std::size_t thumb_bytes =
      static_cast<std::size_t>(limits.max_width / config_.pipeline.thumbnail_scale) *
      static_cast<std::size_t>(limits.max_height / config_.pipeline.thumbnail_scale);
  std::string lcm_error;
  if (!link_.init(config_.lcm.url, channels, thumb_bytes, &lcm_error).ok()) {
    *error = "lcm.url: " + lcm_error;
    return false;
  }
  PoseProcessorConfig pc;
  pc.publish_detections = config_.pipeline.publish_detections;
  pc.thumbnail_period_s = config_.pipeline.thumbnail_period_s;
  pc.thumbnail_scale = config_.pipeline.thumbnail_scale;
  pc.max_markers = config_.detector.max_markers;
  // A sim source stamps with its scene's clock (unpaced, ahead of real time): its stamps are kept.
  pc.timestamps.enabled = config_.camera.backend != CameraBackend::kSim;
  pc.timestamps.past_us = std::int64_t{config_.pipeline.timestamp_window_past_ms} * 1000;
  pc.timestamps.future_us = std::int64_t{config_.pipeline.timestamp_window_future_ms} * 1000;
  s = processor_.init(pc, &detector_, &tracker_, &map_, map_version_, pendingHook(), &link_, &stats_,
                      limits.max_width, limits.max_height);
  if (!s.ok()) {
    *error = "pipeline: " + statusText(s);
    return false;
  }
  pipeline_config_.ring_frames = config_.pipeline.ring_frames;
  pipeline_config_.capture_timeout_ms = captureTimeoutForFps(source_->frameRate());
  pipeline_config_.rt_priority = config_.pipeline.rt_priority;
  pipeline_config_.cpu = config_.pipeline.cpu;
  pipeline_config_.max_frames = max_frames;
  s = pipeline_.init(pipeline_config_, source_.get(), &processor_, &stats_);
  if (!s.ok()) {
    *error = "pipeline.ring_frames: " + statusText(s);
    return false;
  }
  if (uploads_enabled_ && !link_.subscribeMapUploads(&NodeApp::onUpload, this, kUploadQueueMessages).ok()) {
    *error = "lcm: cannot subscribe to " + channels.map_upload;
    return false;
  }
  return true;
}

bool NodeApp::start(std::string* warnings, std::string* error) {
  if (config_.pipeline.mlockall) lockAllMemory(warnings);
  start_ns_ = platform::monotonicNs();
  next_health_ns_ = start_ns_ + static_cast<std::int64_t>(config_.pipeline.health_period_s * 1e9);
  stats_.start(start_ns_);
  // A first health message before any frame: it tells listeners the node is starting. It goes out on both
  // lanes, because the first publish of an LCM instance sets up its sender (it allocates), which must not
  // happen on the frame path (the processing lane) nor later on the main and receive threads (shared).
  publishHealth(start_ns_);
  link_.publish(health_, &link_.health_encoder, link_.channels().health, LcmLink::Lane::kProcessing);
  const Status s = pipeline_.start(warnings);
  if (!s.ok()) {
    *error = std::string("camera.backend ") + cameraBackendName(config_.camera.backend) +
             ": the camera does not start: " + statusText(s);
    return false;
  }
  stop_receive_ = false;
  if (uploads_enabled_) receive_thread_ = std::thread([this] { receiveLoop(); });
  started_ = true;
  return true;
}

void NodeApp::stop() {
  if (!started_) return;
  stop_receive_ = true;
  if (receive_thread_.joinable()) receive_thread_.join();
  pipeline_.stop();
  started_ = false;
}

void NodeApp::receiveLoop() {
  while (!stop_receive_.load(std::memory_order_acquire)) link_.handle(100);
}

PendingMapHook NodeApp::pendingHook() {
  PendingMapHook hook;
  if (uploads_enabled_ && map_manager_ != nullptr) {
    hook.user = map_manager_.get();
    hook.take = [](void* user, MarkerMap* active, std::int32_t* version) {
      return static_cast<MapManager*>(user)->takePending(active, version);
    };
  }
  return hook;
}

void NodeApp::onUpload(std::span<const std::uint8_t> bytes, void* user) {
  auto* self = static_cast<NodeApp*>(user);
  // A refusal over the ack rate (counted as dropped by the map manager): refused, not answered.
  if (!self->map_manager_->handleUpload(bytes, &self->ack_)) {
    self->stats_.map_uploads_rejected.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (self->ack_.reason == map_ack_t::REASON_STORAGE_FAILED &&
      !self->map_manager_->lastStoreError().empty()) {
    // The receive thread, not the frame path; one line per upload the store refused (a signed one).
    const std::string_view why = self->map_manager_->lastStoreError();
    std::fprintf(stderr, "fidpose-node: upload refused: %.*s\n", static_cast<int>(why.size()), why.data());
  }
  auto& counter = self->ack_.accepted ? self->stats_.map_uploads_accepted : self->stats_.map_uploads_rejected;
  counter.fetch_add(1, std::memory_order_relaxed);
  self->link_.publish(self->ack_, &self->link_.ack_encoder, self->link_.channels().map_ack,
                      LcmLink::Lane::kShared);
}

void NodeApp::tick(std::int64_t now_ns) {
  if (!started_ || now_ns < next_health_ns_) return;
  publishHealth(now_ns);
  const auto period_ns = static_cast<std::int64_t>(config_.pipeline.health_period_s * 1e9);
  next_health_ns_ += period_ns;
  if (next_health_ns_ <= now_ns) next_health_ns_ = now_ns + period_ns;  // after a stall, no burst
}

void NodeApp::publishHealth(std::int64_t now_ns) {
  const StatsWindow w = stats_.takeWindow(now_ns);
  health_t& h = health_;
  h.utime = now_ns / 1000;
  h.uptime_us = (now_ns - start_ns_) / 1000;
  h.capture_state = healthCaptureState(pipeline_.captureState(), w.frames > 0);
  h.frames_captured = static_cast<std::int64_t>(pipeline_.framesCaptured());
  h.frames_processed = static_cast<std::int64_t>(stats_.frames_processed.load());
  h.frames_dropped = static_cast<std::int64_t>(pipeline_.framesDropped());
  h.poses_ok = static_cast<std::int64_t>(stats_.poses_ok.load());
  h.markers_dropped = static_cast<std::int64_t>(stats_.markers_dropped.load());
  h.capacity_overflows = static_cast<std::int64_t>(stats_.capacity_overflows.load());
  h.publish_failures = static_cast<std::int64_t>(link_.publishFailures());
  h.fps = static_cast<float>(w.fps);
  h.stats_window_ms = static_cast<std::int32_t>(w.seconds * 1000.0);
  h.latency_p50_us = static_cast<std::int32_t>(std::min<std::int64_t>(w.latency_p50_us, INT32_MAX));
  h.latency_p99_us = static_cast<std::int32_t>(std::min<std::int64_t>(w.latency_p99_us, INT32_MAX));
  h.latency_max_us = static_cast<std::int32_t>(std::min<std::int64_t>(w.latency_max_us, INT32_MAX));
  h.map_version = stats_.map_version.load();
  h.map_markers = stats_.map_markers.load();
  h.map_uploads_accepted = static_cast<std::int32_t>(stats_.map_uploads_accepted.load());
  h.map_uploads_rejected = static_cast<std::int32_t>(stats_.map_uploads_rejected.load());
  h.map_store_fallback = map_manager_ != nullptr && map_manager_->storeFellBack();
  h.map_store_in_doubt = map_manager_ != nullptr && map_manager_->storeInDoubt();
  h.heap_init_bytes = -1;
  h.rss_bytes = residentBytes();
  h.frame_path_allocations = -1;  // counted by the tests (tests/unit/firmware/node), not by this build
  h.frames_restamped = static_cast<std::int64_t>(stats_.frames_restamped.load());
  h.tracker_resets = static_cast<std::int64_t>(stats_.tracker_resets.load());
  h.images_refused = static_cast<std::int64_t>(pipeline_.captureRefused());
  h.buffers_bad_index = static_cast<std::int64_t>(pipeline_.captureBadBuffers());
  h.node_id = config_.map.node_id;
  h.map_keys_loaded = static_cast<std::int8_t>(map_manager_ ? map_manager_->keysLoaded() : 0);
  h.map_uploads_dropped = map_manager_ ? static_cast<std::int64_t>(map_manager_->uploadsDropped()) : 0;
  link_.publish(h, &link_.health_encoder, link_.channels().health, LcmLink::Lane::kShared);
}

// Called on the main thread while the pipeline runs: the map is the processing thread's, so its version and
// size come from the statistics (atomics the processing thread sets at init and at each swap).
std::string NodeApp::startLine() const {
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.4g", source_->frameRate());
  return std::string("fidpose-node: node ") + std::to_string(config_.map.node_id) + ", backend " +
         source_->name() + " " + std::to_string(source_->width()) + "x" + std::to_string(source_->height()) +
         " @ " + fps + " fps, map version " + std::to_string(stats_.map_version.load()) + " (" +
         std::to_string(stats_.map_markers.load()) + " markers), lcm " + config_.lcm.url + ", channels " +
         link_.channels().pose + " " + link_.channels().detections + " " + link_.channels().health +
         (uploads_enabled_ ? " " + link_.channels().map_upload + " -> " + link_.channels().map_ack : "");
}

std::string NodeApp::summaryLine(std::int64_t now_ns) const {
  const StatsWindow run = stats_.runSummary(now_ns);
  char line[256];
  std::snprintf(
      line, sizeof line,
      "fidpose-node summary: frames %llu drops %llu fps %.2f latency_p50_us %lld latency_p99_us %lld "
      "cpu_us_per_frame %.1f",
      static_cast<unsigned long long>(run.frames), static_cast<unsigned long long>(pipeline_.framesDropped()),
      run.fps, static_cast<long long>(run.latency_p50_us), static_cast<long long>(run.latency_p99_us),
      run.cpu_us_per_frame);
  return line;
}

}  // namespace fidpose::node
