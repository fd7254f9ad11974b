// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/fixed_vector.hpp"

namespace fidpose {

/// A traced contour pixel (image coordinates, the binary image's frame removed).
struct ContourPoint {
  std::int32_t x;
  std::int32_t y;
};

/// Receives each traced outer border of a dark region. `points` holds `count` 8-connected border pixels in
/// tracing order. Return false to stop tracing.
using ContourSink = bool (*)(void* context, const ContourPoint* points, int count);

/// Counters of one tracing pass.
struct ContourStats {
  int outer = 0;          ///< outer borders traced
  int holes = 0;          ///< hole borders traced (marked, not reported)
  int small_regions = 0;  ///< outer borders of regions under the size limit (not reported)
  int abandoned = 0;      ///< borders longer than the point capacity (not reported)
};

/// Border following (Suzuki & Abe 1985, "Topological structural analysis of digitized binary images by
/// border following", CVGIP 30(1)) on a binary image with a one-pixel zero frame, 8-connectivity for the
/// dark (1) pixels. Labels are written into the binary image itself: 2 = border pixel, 3 = border pixel
/// whose right neighbour is background (Suzuki's negative label). Outer borders of regions with at least
/// `min_region_px` pixels are handed to the sink; smaller regions are removed (counted, never reported).
class ContourTracer {
 public:
  /// Allocates the point buffer for contours of up to `max_points` pixels.
  bool init(int max_points);

  /// Traces every border of the `width` x `height` image at `binary` (with its frame: row y of the image
  /// is at binary + (y + 1) * stride + 1). The points handed to the sink are moved by (`offset_x`,
  /// `offset_y`): the origin of a binarised region in the whole image.
  ContourStats trace(std::uint8_t* binary, std::ptrdiff_t stride, int width, int height, int min_region_px,
                     ContourSink sink, void* context, int offset_x = 0, int offset_y = 0);

 private:
  /// Follows one border from (x, y) (frame coordinates); returns the number of points, or -1 when the
  /// border is longer than the buffer (it is still followed to the end so its pixels are labelled).
  int follow(std::uint8_t* binary, std::ptrdiff_t stride, int x, int y, int from_dir);

  FixedVector<ContourPoint> points_;
  int offset_x_ = 0;  ///< of the pass in progress, frame included
  int offset_y_ = 0;
};

}  // namespace fidpose
