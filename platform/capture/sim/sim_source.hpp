// SPDX-License-Identifier: Apache-2.0
#pragma once

// The synthetic camera: frames of a scene file rendered by the core's renderer, handed out as a
// FrameSource (openSimSource in platform/capture/capture_config.hpp).
//
// Behaviour, in short:
// - Everything is allocated by open(): the renderer for the scene's camera, supersampling and
//   sub-exposures, the scene lists, `buffers` frame buffers and, with prerender_frames > 0, the stored
//   frames. acquire() and release() never allocate.
// - Frame k of the source's clock (sequence k, from 0 at start()) shows the trajectory frame k modulo the
//   pass length (scene_frame), rendered with the sensor noise of `fidpose sim` (realisation 0), so a frame
//   is byte-identical to what `fidpose sim` writes for that scene frame.
// - Its time stamp is t_capture_us = (monotonic time of start(), us) + k * 1e6 / frame_rate_hz, whether
//   paced or not. Not paced, every frame is handed out in turn (k = frames handed out). Paced, acquire()
//   waits on CLOCK_MONOTONIC until that time, and when the caller is late the frames whose time has
//   passed are skipped as a camera drops them (a gap in sequence, counted in stats().source_lost): the
//   frame handed out is the one due last. Waits longer than the timeout end in kTimeout.
// - Without `loop`, the frame after the last one of the pass returns kUnavailable ("sim scene ended")
//   and state() turns kClosed; start() begins again from frame 0.
// - prerender_frames > 0: that many frames (at most one pass) are rendered at open and replayed; the
//   handed-out image is a view of the stored frame, and the pass length becomes prerender_frames.
// - A scene file is read and checked at open; a failure's Status::detail is a line naming the file, the
//   line, column and key of the problem, held in storage of this module that the next failed open
//   overwrites (open is init-time, one thread).

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "platform/capture/capture_config.hpp"
#include "platform/capture/frame_source.hpp"
#include "scenario/scene_frames.hpp"
#include "scenario/scene_spec.hpp"
#include "sim/renderer.hpp"

namespace fidpose::platform {

/// The text of the scene compiled into the program (platform/capture/sim/default_scene.yaml).
std::string_view defaultSimSceneText();

/// The sim FrameSource; see the file comment. Build it with openSimSource().
class SimSource final : public FrameSource {
 public:
  /// Resolves `scene_text` (named `scene_name` in errors) and allocates everything for `config`. Fills
  /// `info` when not null. On failure the source stays closed.
  Status open(const SimSourceConfig& config, std::string_view scene_text, std::string_view scene_name,
              SimSceneInfo* info);

  Status start() override;
  void stop() override;
  Status acquire(int timeout_ms, CapturedFrame* frame) override;
  void release(int slot) override;

  [[nodiscard]] CaptureState state() const override { return state_; }
  [[nodiscard]] const CaptureStats& stats() const override { return stats_; }
  [[nodiscard]] int width() const override { return spec_.camera.camera.width; }
  [[nodiscard]] int height() const override { return spec_.camera.camera.height; }
  [[nodiscard]] int bufferCount() const override { return config_.buffers; }
  /// The scene's frame rate when paced, else 0.
  [[nodiscard]] double frameRate() const override;
  [[nodiscard]] const char* name() const override { return "sim"; }

  /// The resolved scene (its truth: buildFrame of scene_frame gives every target's pose).
  [[nodiscard]] const SceneSpec& scene() const { return spec_; }
  /// Frames of one pass: the scene's frames, or prerender_frames when replaying.
  [[nodiscard]] int passLength() const { return pass_length_; }

 private:
  Status renderInto(int scene_frame, std::uint8_t* out);
  [[nodiscard]] std::size_t frameBytes() const;

  SimSourceConfig config_;
  SceneSpec spec_;
  Renderer renderer_;
  FrameBuilder builder_;
  std::vector<std::uint8_t> buffers_;    ///< config_.buffers frames, back to back (live rendering)
  std::vector<std::uint8_t> prerender_;  ///< prerender_frames frames, back to back
  std::vector<std::uint8_t> held_;       ///< per slot: 1 while handed out
  int held_count_ = 0;
  int pass_length_ = 0;
  bool opened_ = false;
  CaptureState state_ = CaptureState::kClosed;
  CaptureStats stats_;
  std::uint64_t next_ = 0;  ///< frames handed out since start()
  std::int64_t start_ns_ = 0;
  std::int64_t period_ns_ = 0;
};

}  // namespace fidpose::platform
