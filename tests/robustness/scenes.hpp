// SPDX-License-Identifier: Apache-2.0
#pragma once

// Random image content for the robustness test, deterministic by seed.

#include <string>

#include "test_images.hpp"

namespace fidpose::robustness {

/// A random image of `w` x `h` (stride `stride`, 0 = w) without markers: noise, salt and pepper,
/// rectangles, polygons (also self-crossing), discs, gradients, stripes, blur. `name` describes it.
TestImage randomClutter(Rng& rng, int w, int h, std::ptrdiff_t stride, std::string& name);

/// A random image with 1..max_markers marker-like objects: real codes of any predefined dictionary,
/// random codes, dot markers with 0..12 dots, of 3..`max_side` px, rotated, skewed, overlapping, partly
/// outside the image, on a random background, with optional noise and blur.
TestImage randomMarkers(Rng& rng, int w, int h, std::ptrdiff_t stride, int max_markers, int max_side,
                        std::string& name);

/// A clean grid of `cols` x `rows` coded markers of `dict` (ids 0, 1, ...), `side` px each, on white.
TestImage markerGrid(DictionaryId dict, int cols, int rows, int side, int gap);

}  // namespace fidpose::robustness
