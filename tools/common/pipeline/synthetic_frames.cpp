// SPDX-License-Identifier: Apache-2.0
#include "tools/common/pipeline/synthetic_frames.hpp"

#include <algorithm>
#include <string>

#include "sim/rng.hpp"
#include "sim/scene_builder.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

namespace {

void check(const Status& status, const char* what) {
  if (status.ok()) return;
  std::string text = std::string(what) + ": " + statusMessage(status.code);
  if (status.detail != nullptr) text += std::string(" (") + status.detail + ")";
  throw ToolError(text);
}

}  // namespace

SyntheticFrame SyntheticRenderer::render(const SyntheticSpec& spec, std::uint64_t seed) {
  if (spec.width > max_width_ || spec.height > max_height_) {
    RendererLimits limits;
    limits.max_width = std::max(spec.width, max_width_);
    limits.max_height = std::max(spec.height, max_height_);
    check(renderer_.init(limits), "cannot create the renderer");
    max_width_ = limits.max_width;
    max_height_ = limits.max_height;
  }
  const double focal = spec.focal_px > 0.0 ? spec.focal_px : static_cast<double>(spec.width);
  const PinholeRadtan camera = PinholeRadtan::ideal(spec.width, spec.height, focal);

  RandomMarkerSceneParams scene_params;
  scene_params.count = spec.markers;
  scene_params.style = MarkerStyle::kCoded;
  scene_params.dictionary = spec.dictionary;
  scene_params.side_px_min = spec.side_px_min;
  scene_params.side_px_max = spec.side_px_max;
  scene_params.max_tilt_rad = spec.max_tilt_rad;
  // A smooth textured background rather than a flat one, so that thresholding has something to do.
  scene_params.background.kind = BackgroundKind::kValueNoise;
  scene_params.background.a = 0.55;
  scene_params.background.b = 0.2;
  scene_params.background.cell_px = 96.0;
  scene_params.background.seed = mix64(seed ^ 0x5eedULL);
  buildRandomMarkerScene(scene_params, camera, seed, &scene_);

  SensorParams sensor;
  sensor.noise_sigma = spec.noise_sigma;
  sensor.blur_sigma_px = spec.blur_sigma_px;

  SyntheticFrame frame;
  frame.grey.create(spec.height, spec.width, CV_8UC1);
  const ImageViewMut out{frame.grey.ptr<std::uint8_t>(0), spec.width, spec.height,
                         static_cast<std::ptrdiff_t>(frame.grey.step[0])};
  check(renderer_.render(scene_, camera, sensor, mix64(seed + 1), out), "cannot render the scene");
  for (const MarkerTruth& t : renderer_.truth()) {
    if (!t.visible) continue;
    LabelledQuad quad;
    quad.id = t.id;
    std::copy(std::begin(t.corners), std::end(t.corners), quad.corners.begin());
    frame.truth.push_back(quad);
  }
  return frame;
}

}  // namespace fidpose::tools
