// SPDX-License-Identifier: Apache-2.0
#pragma once

// Renders the frames of a scenario: the clean image of a frame (motion blur included) once, then any
// number of sensor realisations of it. `fidpose sim` writes realisation 0 of every frame; `fidpose eval`'s
// Monte Carlo re-renders realisations 1..N of chosen frames.

#include <cstddef>
#include <vector>

#include "core/status.hpp"
#include "image/image_view.hpp"
#include "scenario/scene_frames.hpp"
#include "scenario/scene_spec.hpp"
#include "sim/renderer.hpp"

namespace fidpose {

/// The bytes ScenarioRenderer::init allocates for `spec` (its Renderer's buffers, as Renderer::init sizes
/// them: the rasteriser's two double accumulators on the supersampled grid, the clean and blurred images,
/// the blur pass, the supersampled image and the sub-exposure sum when used, rows, the noise lattice and
/// the marker truth). The per-frame scene lists come on top (small: a few hundred bytes per marker). With
/// W x H pixels at supersample k that is about (20 k^2 + 4 k + 8) W H bytes, 4 k^2 W H more with motion
/// blur: at most kRendererBytesPerSupersampledPixel per supersampled pixel, so within the scene limit of
/// kMaxSceneSupersampledPixels a renderer needs about 2 GiB at most.
std::size_t scenarioRendererBytes(const SceneSpec& spec);

/// One scenario's frames through the renderer. Allocates at init (and the per-frame scene lists grow to
/// the largest frame once); the spec must outlive it.
///
///     ScenarioRenderer r;
///     if (!r.init(spec).ok()) ...
///     r.renderFrame(k);
///     r.exposeFrame(0, image);           // the frame as `fidpose sim` writes it
///     for (int i = 1; i <= n; ++i) r.exposeFrame(i, image);  // Monte Carlo realisations
class ScenarioRenderer {
 public:
  /// Sizes the renderer for the scene's camera, supersampling and sub-exposures.
  Status init(const SceneSpec& spec);

  /// Builds and draws the clean image of frame `frame` (0 <= frame < spec.frames).
  Status renderFrame(int frame);

  /// The 8-bit image of the last rendered frame with the sensor noise of `realisation`.
  Status exposeFrame(int realisation, ImageViewMut out);

  /// The truth of the last rendered frame, and the renderer's marker truth (FrameTruth::owners order).
  [[nodiscard]] const FrameTruth& truth() const { return truth_; }
  [[nodiscard]] const FixedVector<MarkerTruth>& markerTruth() const { return renderer_.truth(); }
  [[nodiscard]] const RenderStats& stats() const { return renderer_.stats(); }

 private:
  const SceneSpec* spec_ = nullptr;
  Renderer renderer_;
  std::vector<Scene> scenes_;
  FrameTruth truth_;
  int frame_ = -1;
};

}  // namespace fidpose
