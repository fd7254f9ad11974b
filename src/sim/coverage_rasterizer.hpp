// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>

#include "core/fixed_vector.hpp"
#include "core/geometry2d.hpp"

namespace fidpose {

/// Exact area coverage of polygons on a pixel grid (signed-area accumulation, as in font rasterisers).
///
/// Directed line segments are accumulated; for a set of segments forming closed contours, the coverage of
/// pixel (x, y) — the square [x - 1/2, x + 1/2] x [y - 1/2, y + 1/2] (OpenCV convention) — is the integral
/// of the winding number over that square, computed analytically (no sampling). Sign: a contour with
/// positive shoelace area sum(x_i y_{i+1} - x_{i+1} y_i) / 2 in pixel coordinates (clockwise as seen on
/// screen, y down) has positive coverage. Two channels are accumulated at once with separate weights
/// (the renderer uses one for alpha and one for premultiplied colour). Segments may extend outside the
/// image; what lies outside is clipped exactly.
///
///     CoverageRasterizer r;  r.init(640, 480);
///     r.addSegment(a, b, 1.0, 0.0); ...                 // closed contours
///     r.resolve([&](int x, int y, double c0, double c1) {...});  // visits the touched pixels, then clears
class CoverageRasterizer {
 public:
  /// Allocates the accumulation buffers for images up to max_width x max_height. Init-time only.
  void init(int max_width, int max_height);

  /// Sets the image size of the next contours (<= the init size) and clears.
  void setSize(int width, int height);

  /// Accumulates the directed segment a -> b (pixels) with weight w0 in channel 0 and w1 in channel 1.
  void addSegment(Point2 a, Point2 b, double w0, double w1);

  /// True when some segment touched the image since the last resolve.
  [[nodiscard]] bool touched() const { return x_min_ <= x_max_ && y_min_ <= y_max_; }

  /// Calls `fn(x, y, c0, c1)` for every pixel of the touched bounding box, row by row, with the
  /// accumulated coverage of each channel, and clears the accumulators for the next contours.
  template <typename Fn>
  void resolve(Fn&& fn) {
    if (!touched()) return;
    const int x_end = x_max_ + 2 < acc_width_ ? x_max_ + 2 : acc_width_;
    for (int y = y_min_; y <= y_max_; ++y) {
      double* a0 = acc0_.data() + static_cast<std::ptrdiff_t>(y) * acc_width_;
      double* a1 = acc1_.data() + static_cast<std::ptrdiff_t>(y) * acc_width_;
      double s0 = 0.0;
      double s1 = 0.0;
      for (int x = x_min_; x < x_end; ++x) {
        s0 += a0[x];
        s1 += a1[x];
        a0[x] = 0.0;
        a1[x] = 0.0;
        if (x < width_) fn(x, y, s0, s1);
      }
    }
    resetBounds();
  }

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  void addRowPiece(int row, double u0, double u1, double dv, double w0, double w1);
  void addCellPiece(int row, double u0, double u1, double dv, double w0, double w1);
  void resetBounds();

  FixedVector<double> acc0_;
  FixedVector<double> acc1_;
  int max_width_ = 0;
  int max_height_ = 0;
  int width_ = 0;
  int height_ = 0;
  int acc_width_ = 0;  ///< width_ + 2: room for contributions right of the last pixel
  int x_min_ = 0, x_max_ = -1, y_min_ = 0, y_max_ = -1;
};

}  // namespace fidpose
