// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/sim/sim_source.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <string>

#include "platform/clock/monotonic_clock.hpp"
#include "platform/files/text_file.hpp"
#include "scenario/scene_file.hpp"
#include "scenario/scene_frames.hpp"
#include "sim/sensor.hpp"
#include "text/utf8.hpp"

namespace fidpose::platform {
namespace {

constexpr int kMinBuffers = 2;
constexpr int kMaxBuffers = 32;
constexpr std::size_t kMaxSceneBytes = 16u << 20;
/// Largest memory the stored frames of prerender_frames may take, bytes.
constexpr std::size_t kMaxPrerenderBytes = std::size_t{1} << 30;

// The reason of the last failed open (init-time, one thread), so that Status::detail can name the file,
// the line and the key at fault.
char g_open_error[512];

Status openFailure(StatusCode code, const std::string& what) {
  std::snprintf(g_open_error, sizeof g_open_error, "%s", what.c_str());
  return Status::failure(code, g_open_error);
}

void sleepUntilNs(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1000000000);
  ts.tv_nsec = static_cast<long>(t_ns % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
}

Status fillInfo(const SceneSpec& spec, SimSceneInfo* info) {
  const PinholeRadtan& pc = spec.camera.pipeline_camera;
  info->camera =
      CameraModel::radTan(pc.width, pc.height, pc.fx, pc.fy, pc.cx, pc.cy, std::span<const double>(pc.dist));
  info->fps = spec.camera.frame_rate_hz;
  info->frames = spec.frames;
  if (info->map == nullptr || spec.targets.empty()) return Status::success();
  MarkerMap& map = *info->map;
  const TargetSpec& target = spec.targets.front();
  if (map.capacity() < target.markers.size())
    return openFailure(StatusCode::kCapacityExceeded, "sim scene: target '" + target.name + "' has " +
                                                          std::to_string(target.markers.size()) +
                                                          " markers, more than the map's capacity of " +
                                                          std::to_string(map.capacity()));
  map.clear();
  const std::string name(utf8Prefix(target.name, MarkerMap::kMaxNameLength));
  if (!map.setName(name).ok())
    return openFailure(StatusCode::kInvalidArgument,
                       "sim scene: target name '" + target.name + "' is not usable as a map name");
  map.setFrame("T of target '" + std::string(utf8Prefix(name, 40)) + "' in the scene file");
  for (const MapMarker& m : target.markers) {
    const Status s = map.add(m);
    if (!s.ok())
      return openFailure(s.code, "sim scene: target '" + target.name +
                                     "': " + (s.detail != nullptr ? s.detail : "marker refused by the map"));
  }
  return Status::success();
}

}  // namespace

Status SimSource::open(const SimSourceConfig& config, std::string_view scene_text,
                       std::string_view scene_name, SimSceneInfo* info) {
  opened_ = false;
  state_ = CaptureState::kClosed;
  const std::string where(scene_name);
  if (config.buffers < kMinBuffers || config.buffers > kMaxBuffers)
    return openFailure(StatusCode::kInvalidArgument,
                       "sim source: buffers must be 2..32 (got " + std::to_string(config.buffers) + ")");
  if (config.prerender_frames < 0)
    return openFailure(StatusCode::kInvalidArgument, "sim source: prerender_frames must be >= 0 (got " +
                                                         std::to_string(config.prerender_frames) + ")");
  SceneSpec spec;
  const ParseError e = parseSceneFile(scene_text, &spec);
  if (!e.ok()) return openFailure(StatusCode::kParseError, where + ": " + e.toString());
  if (spec.frames <= 0 || !(spec.camera.frame_rate_hz > 0.0))
    return openFailure(StatusCode::kInvalidArgument, where + ": the scene has no frames or no frame rate");
  const Status sensor_ok = validateSensorParams(spec.camera.sensor);
  if (!sensor_ok.ok())
    return openFailure(
        StatusCode::kInvalidArgument,
        where + ": camera.sensor: " + (sensor_ok.detail != nullptr ? sensor_ok.detail : "invalid"));
  spec_ = std::move(spec);
  config_ = config;

  RendererLimits limits;
  limits.max_width = spec_.camera.camera.width;
  limits.max_height = spec_.camera.camera.height;
  limits.max_supersample = spec_.camera.supersample;
  limits.max_exposure_subframes = std::max(1, spec_.camera.motion_samples);
  std::size_t markers = 0;
  for (const TargetSpec& t : spec_.targets) markers += t.markers.size();
  limits.max_markers = static_cast<int>(std::max<std::size_t>(markers, 1));
  Status s = renderer_.init(limits);
  if (!s.ok())
    return openFailure(s.code, where + ": renderer: " + (s.detail != nullptr ? s.detail : "cannot size it"));
  s = builder_.init(spec_);
  if (!s.ok()) return openFailure(s.code, where + ": " + (s.detail != nullptr ? s.detail : "bad scene"));

  const std::size_t bytes = frameBytes();
  pass_length_ = spec_.frames;
  prerender_.clear();
  buffers_.clear();
  if (config_.prerender_frames > 0) {
    pass_length_ = std::min(config_.prerender_frames, spec_.frames);
    if (bytes * static_cast<std::size_t>(pass_length_) > kMaxPrerenderBytes)
      return openFailure(StatusCode::kCapacityExceeded,
                         "sim source: " + std::to_string(pass_length_) + " prerendered frames of " +
                             std::to_string(bytes) + " bytes exceed the 1 GiB allowed");
    prerender_.assign(bytes * static_cast<std::size_t>(pass_length_), 0);
    for (int k = 0; k < pass_length_; ++k) {
      s = renderInto(k, prerender_.data() + bytes * static_cast<std::size_t>(k));
      if (!s.ok())
        return openFailure(s.code, where + ": rendering frame " + std::to_string(k) + ": " +
                                       (s.detail != nullptr ? s.detail : "failed"));
    }
  } else {
    buffers_.assign(bytes * static_cast<std::size_t>(config_.buffers), 0);
    // One frame rendered now checks the scene against the renderer before the node relies on it.
    s = renderInto(0, buffers_.data());
    if (!s.ok())
      return openFailure(s.code,
                         where + ": rendering frame 0: " + (s.detail != nullptr ? s.detail : "failed"));
  }
  held_.assign(static_cast<std::size_t>(config_.buffers), 0);
  held_count_ = 0;
  period_ns_ = static_cast<std::int64_t>(1e9 / spec_.camera.frame_rate_hz + 0.5);
  if (info != nullptr) {
    s = fillInfo(spec_, info);
    if (!s.ok()) return s;
  }
  opened_ = true;
  return Status::success();
}

std::size_t SimSource::frameBytes() const {
  return static_cast<std::size_t>(spec_.camera.camera.width) *
         static_cast<std::size_t>(spec_.camera.camera.height);
}

double SimSource::frameRate() const { return config_.paced ? spec_.camera.frame_rate_hz : 0.0; }

Status SimSource::renderInto(int scene_frame, std::uint8_t* out) {
  Status s = builder_.build(scene_frame);
  if (!s.ok()) return s;
  RenderParams params;
  params.supersample = spec_.camera.supersample;
  s = renderer_.renderCleanExposure(builder_.scenes(), builder_.sceneCount(), spec_.camera.camera, params,
                                    builder_.sceneCount() / 2);
  if (!s.ok()) return s;
  const int w = spec_.camera.camera.width;
  const int h = spec_.camera.camera.height;
  return renderer_.applySensor(spec_.camera.sensor, frameNoiseSeed(spec_.seed, scene_frame, 0),
                               ImageViewMut{out, w, h, w});
}

Status SimSource::start() {
  if (!opened_) return Status::failure(StatusCode::kInvalidArgument, "sim source started before open");
  std::fill(held_.begin(), held_.end(), std::uint8_t{0});
  held_count_ = 0;
  next_ = 0;
  stats_ = CaptureStats{};
  start_ns_ = monotonicNs();
  state_ = CaptureState::kStreaming;
  return Status::success();
}

void SimSource::stop() {
  std::fill(held_.begin(), held_.end(), std::uint8_t{0});
  held_count_ = 0;
  state_ = CaptureState::kClosed;
}

Status SimSource::acquire(int timeout_ms, CapturedFrame* frame) {
  if (frame == nullptr) return Status::failure(StatusCode::kInvalidArgument, "acquire: null frame");
  if (state_ != CaptureState::kStreaming) {
    if (opened_ && next_ >= static_cast<std::uint64_t>(pass_length_) && !config_.loop)
      return Status::failure(StatusCode::kUnavailable, "sim scene ended (loop off)");
    return Status::failure(StatusCode::kUnavailable, "sim source not started");
  }
  if (config_.paced) {
    // Like a camera whose reader fell behind: the frames whose time has passed are lost, not queued.
    const std::int64_t elapsed_ns = monotonicNs() - start_ns_;
    const auto current = static_cast<std::uint64_t>(elapsed_ns > 0 ? elapsed_ns / period_ns_ : 0);
    if (current > next_) {
      stats_.source_lost += current - next_;
      next_ = current;
    }
  }
  if (!config_.loop && next_ >= static_cast<std::uint64_t>(pass_length_)) {
    state_ = CaptureState::kClosed;
    return Status::failure(StatusCode::kUnavailable, "sim scene ended (loop off)");
  }
  if (held_count_ >= config_.buffers - 1)
    return Status::failure(StatusCode::kCapacityExceeded, "sim source: every free buffer is held");
  int slot = 0;
  while (held_[static_cast<std::size_t>(slot)] != 0) ++slot;

  const std::int64_t due_ns = start_ns_ + static_cast<std::int64_t>(next_) * period_ns_;
  if (config_.paced && timeout_ms >= 0) {
    const std::int64_t deadline_ns = monotonicNs() + std::int64_t{timeout_ms} * 1000000;
    if (due_ns > deadline_ns) {
      sleepUntilNs(deadline_ns);
      ++stats_.timeouts;
      return Status::failure(StatusCode::kTimeout, "sim source: next frame not due within the timeout");
    }
  }

  const int scene_frame = static_cast<int>(next_ % static_cast<std::uint64_t>(pass_length_));
  const std::size_t bytes = frameBytes();
  const std::uint8_t* data = nullptr;
  if (!prerender_.empty()) {
    data = prerender_.data() + bytes * static_cast<std::size_t>(scene_frame);
  } else {
    std::uint8_t* out = buffers_.data() + bytes * static_cast<std::size_t>(slot);
    const Status s = renderInto(scene_frame, out);
    if (!s.ok()) {
      ++stats_.errors;
      ++next_;
      return Status::failure(StatusCode::kIoError, "sim source: rendering a frame failed");
    }
    data = out;
  }
  if (config_.paced) sleepUntilNs(due_ns);

  const int w = spec_.camera.camera.width;
  frame->image = ImageView{data, w, spec_.camera.camera.height, w};
  frame->t_capture_us = (start_ns_ + static_cast<std::int64_t>(next_) * period_ns_) / 1000;
  frame->t_ready_ns = monotonicNs();
  frame->sequence = next_;
  frame->scene_frame = scene_frame;
  frame->slot = slot;
  held_[static_cast<std::size_t>(slot)] = 1;
  ++held_count_;
  ++next_;
  ++stats_.frames;
  return Status::success();
}

void SimSource::release(int slot) {
  if (slot < 0 || slot >= static_cast<int>(held_.size()) || held_[static_cast<std::size_t>(slot)] == 0)
    return;
  held_[static_cast<std::size_t>(slot)] = 0;
  --held_count_;
}

Status openSimSource(const SimSourceConfig& config, std::unique_ptr<FrameSource>* source,
                     SimSceneInfo* info) {
  if (source == nullptr) return Status::failure(StatusCode::kInvalidArgument, "openSimSource: null source");
  std::string text;
  std::string name = "the built-in sim scene";
  if (!config.scene_path.empty()) {
    std::string why;
    if (!readTextFile(config.scene_path, &text, &why, kMaxSceneBytes))
      return openFailure(StatusCode::kIoError, "sim scene: " + why);
    name = config.scene_path;
  } else {
    text = std::string(defaultSimSceneText());
  }
  auto sim = std::make_unique<SimSource>();
  const Status s = sim->open(config, text, name, info);
  if (!s.ok()) return s;
  *source = std::move(sim);
  return Status::success();
}

}  // namespace fidpose::platform
