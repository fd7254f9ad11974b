// SPDX-License-Identifier: Apache-2.0
#include "scenario/scenario_renderer.hpp"

#include <algorithm>

namespace fidpose {

std::size_t scenarioRendererBytes(const SceneSpec& spec) {
  const auto w = static_cast<std::size_t>(spec.camera.camera.width);
  const auto h = static_cast<std::size_t>(spec.camera.camera.height);
  const auto k = static_cast<std::size_t>(spec.camera.supersample);
  std::size_t markers = 0;
  for (const TargetSpec& t : spec.targets) markers += t.markers.size();
  const std::size_t pixels = w * h;
  std::size_t bytes = 2 * sizeof(double) * (w * k + 2) * (h * k);               // CoverageRasterizer::init
  bytes += sizeof(float) * (2 * pixels + pixels * k);                           // clean, blurred, blur pass
  if (k > 1) bytes += sizeof(float) * pixels * k * k;                           // the supersampled image
  if (spec.camera.motion_samples > 1) bytes += sizeof(float) * pixels * k * k;  // the sub-exposure sum
  bytes += sizeof(float) * (3 * w + 2 * (w * k + 4));                           // rows, the noise lattice
  bytes += sizeof(MarkerTruth) * std::max<std::size_t>(markers, 1);
  return bytes;
}

Status ScenarioRenderer::init(const SceneSpec& spec) {
  spec_ = &spec;
  frame_ = -1;
  RendererLimits limits;
  limits.max_width = spec.camera.camera.width;
  limits.max_height = spec.camera.camera.height;
  limits.max_supersample = spec.camera.supersample;
  limits.max_exposure_subframes = spec.camera.motion_samples;
  std::size_t markers = 0;
  for (const TargetSpec& t : spec.targets) markers += t.markers.size();
  limits.max_markers = static_cast<int>(std::max<std::size_t>(markers, 1));
  return renderer_.init(limits);
}

Status ScenarioRenderer::renderFrame(int frame) {
  if (spec_ == nullptr) return Status::failure(StatusCode::kInvalidArgument, "renderFrame before init");
  if (frame < 0 || frame >= spec_->frames)
    return Status::failure(StatusCode::kInvalidArgument, "frame out of range");
  buildFrame(*spec_, frame, &scenes_, &truth_);
  RenderParams params;
  params.supersample = spec_->camera.supersample;
  const Status s = renderer_.renderCleanExposure(scenes_.data(), static_cast<int>(scenes_.size()),
                                                 spec_->camera.camera, params, frameTimeSubExposure(*spec_));
  frame_ = s.ok() ? frame : -1;
  return s;
}

Status ScenarioRenderer::exposeFrame(int realisation, ImageViewMut out) {
  if (frame_ < 0)
    return Status::failure(StatusCode::kInvalidArgument, "exposeFrame without a rendered frame");
  return renderer_.applySensor(spec_->camera.sensor, frameNoiseSeed(spec_->seed, frame_, realisation), out);
}

}  // namespace fidpose
