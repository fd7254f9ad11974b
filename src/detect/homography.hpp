// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/geometry2d.hpp"
#include "image/image_view.hpp"

namespace fidpose {

/// The projective map of the unit square onto a quadrilateral: (0,0) -> q[0], (1,0) -> q[1],
/// (1,1) -> q[2], (0,1) -> q[3] (Heckbert 1989, "Fundamentals of texture mapping and image warping", 2.2.3).
struct SquareHomography {
  double a = 1, b = 0, c = 0, d = 0, e = 1, f = 0, g = 0, h = 0;

  /// False when the quad is degenerate.
  bool fit(const Point2 q[4]) {
    const double dx1 = q[1].x - q[2].x, dx2 = q[3].x - q[2].x, dx3 = q[0].x - q[1].x + q[2].x - q[3].x;
    const double dy1 = q[1].y - q[2].y, dy2 = q[3].y - q[2].y, dy3 = q[0].y - q[1].y + q[2].y - q[3].y;
    if (dx3 == 0.0 && dy3 == 0.0) {
      g = h = 0.0;
    } else {
      const double den = dx1 * dy2 - dx2 * dy1;
      if (std::fabs(den) < 1e-12) return false;
      g = (dx3 * dy2 - dx2 * dy3) / den;
      h = (dx1 * dy3 - dx3 * dy1) / den;
    }
    a = q[1].x - q[0].x + g * q[1].x;
    b = q[3].x - q[0].x + h * q[3].x;
    c = q[0].x;
    d = q[1].y - q[0].y + g * q[1].y;
    e = q[3].y - q[0].y + h * q[3].y;
    f = q[0].y;
    return true;
  }

  /// Image point of square coordinates (u, v).
  [[nodiscard]] Point2 map(double u, double v) const {
    const double w = 1.0 / (g * u + h * v + 1.0);
    return {(a * u + b * v + c) * w, (d * u + e * v + f) * w};
  }
};

/// Bilinear interpolation of `img` at (x, y), clamped to the image.
inline double sampleBilinear(const ImageView& img, double x, double y) {
  x = std::clamp(x, 0.0, static_cast<double>(img.width - 1));
  y = std::clamp(y, 0.0, static_cast<double>(img.height - 1));
  const int x0 = std::min(static_cast<int>(x), img.width - 2 < 0 ? 0 : img.width - 2);
  const int y0 = std::min(static_cast<int>(y), img.height - 2 < 0 ? 0 : img.height - 2);
  const int x1 = std::min(x0 + 1, img.width - 1);
  const int y1 = std::min(y0 + 1, img.height - 1);
  const double fx = x - x0;
  const double fy = y - y0;
  const std::uint8_t* r0 = img.row(y0);
  const std::uint8_t* r1 = img.row(y1);
  const double top = r0[x0] + fx * (r0[x1] - r0[x0]);
  const double bot = r1[x0] + fx * (r1[x1] - r1[x0]);
  return top + fy * (bot - top);
}

}  // namespace fidpose
