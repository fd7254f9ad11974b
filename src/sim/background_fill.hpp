// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "sim/scene.hpp"

namespace fidpose {

/// Fills the background of a w x h image (reflectance units) on its k-times grid: `img` is (w k) x (h k)
/// with row stride `stride` elements, sub-pixel (i, j) at image coordinate ((i + 1/2)/k - 1/2,
/// (j + 1/2)/k - 1/2); k = 1 is the image itself. Every value is the mean over its (sub-)pixel's square
/// (value noise: the value at its centre). `scratch` holds at least 2 * (w k + 4) floats. No allocation.
void fillBackground(const Background& bg, int w, int h, int k, float* img, int stride, float* scratch);

}  // namespace fidpose
