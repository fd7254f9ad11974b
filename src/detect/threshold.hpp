// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/fixed_vector.hpp"
#include "core/geometry2d.hpp"
#include "image/image_view.hpp"

namespace fidpose {

/// Local adaptive binarisation over a pyramid of tiles.
///
/// The image is cut into square tiles; each tile's min and max are taken over its 3x3 tile neighbourhood at
/// three scales (tile, 4 tiles, 16 tiles). Where the finest neighbourhood's range reaches `min_contrast`
/// grey levels, a pixel is dark when below its mid-point. A tile without that contrast is uniform: it is
/// dark as a whole when its own mid-level is below the mid-point of the finest coarser scale that has
/// contrast by at least min_contrast / 2, else bright. The coarser scales keep wide uniform dark areas (the
/// border of a marker seen from close up) dark, which a single small window would break up, without cutting
/// the noise of flat areas into speckle.
///
/// The output is a binary image with a one-pixel zero frame: `out[(y + 1) * outStride() + (x + 1)]` is 1
/// for a dark pixel (x, y), 0 otherwise. Binarising a region of the image gives the same value, pixel for
/// pixel, as binarising the whole image: the tile grid stays anchored at the image's origin, and the tile
/// statistics are taken over the region grown to whole blocks of the coarsest scale plus one block (the
/// reach of the coarsest 3x3 neighbourhood).
class AdaptiveThreshold {
 public:
  /// Allocates for images up to `max_width` x `max_height`. `tile_px` in 2..32, `min_contrast` in 1..255.
  bool init(int max_width, int max_height, int tile_px, int min_contrast);

  /// Binarises `image` (which must fit the init size) into the internal buffer.
  void apply(const ImageView& image);
  /// Binarises only `region` of `image` (non-empty, inside the image): pixel (x, y) of the region is at
  /// `binary()[(y - region.y0 + 1) * outStride() + (x - region.x0 + 1)]`, with a zero frame around the
  /// region, and has the value apply(image) gives it.
  void apply(const ImageView& image, const PixelRect& region);

  [[nodiscard]] std::uint8_t* binary() { return binary_.data(); }
  [[nodiscard]] const std::uint8_t* binary() const { return binary_.data(); }
  [[nodiscard]] std::ptrdiff_t outStride() const { return out_stride_; }

 private:
  void tileMinMax(const ImageView& image);
  void buildThresholds();

  int tile_ = 4;
  int min_contrast_ = 16;
  int max_tiles_x_ = 0;
  int max_tiles_y_ = 0;
  int tiles_x_ = 0;
  int tiles_y_ = 0;
  std::ptrdiff_t out_stride_ = 0;
  FixedVector<std::uint8_t> binary_;
  // Per tile at the three scales: min and max, then their 3x3 dilations.
  FixedVector<std::uint8_t> min_[3], max_[3], lmin_[3], lmax_[3];
  FixedVector<std::uint8_t> threshold_;  ///< per finest tile; 0 = nothing is dark
  FixedVector<std::uint8_t> col_min_, col_max_, row_threshold_;
  FixedVector<std::uint8_t> tmp_min_, tmp_max_;  ///< row pass of the 3x3 dilation
  FixedVector<std::int16_t> coarse_level_;       ///< per scale-1 tile: decision level of uniform tiles
  FixedVector<std::uint8_t> tile_level_;         ///< the same, spread over one row of finest tiles
};

}  // namespace fidpose
