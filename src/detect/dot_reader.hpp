// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "core/geometry2d.hpp"
#include "image/image_view.hpp"

namespace fidpose {

/// What readDotMarker saw.
struct DotReading {
  int dots = 0;          ///< k, the number of dots
  bool inverse = false;  ///< white dots on an all-black square
  double margin = 0.0;   ///< mean over samples of |v - threshold| / (contrast / 2), clipped to 1
};

/// Identifies a dot marker (dots/dot_layout.hpp) inside a quad (corners clockwise on screen): samples the
/// rectified interior, splits dots from background (Otsu), labels the dots and accepts only a die face of
/// 1..max_dots round dots at the layout's grid positions in some quarter-turn orientation, inside a dark
/// frame. Allocation-free. False when the quad is not a dot marker.
bool readDotMarker(const ImageView& image, const Point2 quad[4], double min_contrast, int max_dots,
                   DotReading* reading);

}  // namespace fidpose
