// SPDX-License-Identifier: Apache-2.0
#include "detect/decode.hpp"

#include <algorithm>
#include <cmath>

#include "detect/homography.hpp"

namespace fidpose {

bool readCellGrid(const ImageView& image, const Point2 quad[4], int grid, double* cells, double* spread) {
  SquareHomography hmap;
  if (grid < 3 || grid > kMaxGrid || !hmap.fit(quad)) return false;
  const double step = 1.0 / grid;
  constexpr double kOffsets[3] = {-0.25, 0.0, 0.25};
  // The homography's products with each sample's u and v, formed once per column and row of samples
  // rather than per sample; the sums and the division are SquareHomography::map's, in its order.
  double au[3 * kMaxGrid], du[3 * kMaxGrid], gu[3 * kMaxGrid];
  double bv[3 * kMaxGrid], ev[3 * kMaxGrid], hv[3 * kMaxGrid];
  for (int i = 0; i < grid; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double t = (i + 0.5 + kOffsets[k]) * step;
      au[3 * i + k] = hmap.a * t;
      du[3 * i + k] = hmap.d * t;
      gu[3 * i + k] = hmap.g * t;
      bv[3 * i + k] = hmap.b * t;
      ev[3 * i + k] = hmap.e * t;
      hv[3 * i + k] = hmap.h * t;
    }
  }
  for (int r = 0; r < grid; ++r) {
    for (int c = 0; c < grid; ++c) {
      double sum = 0.0;
      double lo = 1e9, hi = -1e9;
      for (int ky = 3 * r; ky < 3 * r + 3; ++ky) {
        for (int kx = 3 * c; kx < 3 * c + 3; ++kx) {
          const double w = 1.0 / (gu[kx] + hv[ky] + 1.0);
          const double v =
              sampleBilinear(image, (au[kx] + bv[ky] + hmap.c) * w, (du[kx] + ev[ky] + hmap.f) * w);
          sum += v;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
      cells[r * grid + c] = sum / 9.0;
      if (spread) spread[r * grid + c] = hi - lo;
    }
  }
  return true;
}

double surroundMean(const ImageView& image, const Point2 quad[4], int grid) {
  SquareHomography hmap;
  if (!hmap.fit(quad)) return 0.0;
  const double out = -0.5 / grid;
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < grid; ++k) {
    const double t = (k + 0.5) / grid;
    const Point2 p[4] = {hmap.map(t, out), hmap.map(1.0 - out, t), hmap.map(t, 1.0 - out), hmap.map(out, t)};
    for (const Point2& q : p) {
      sum += sampleBilinear(image, q.x, q.y);
      ++n;
    }
  }
  return sum / n;
}

double borderMean(const double* cells, int grid) {
  double sum = 0.0;
  for (int i = 0; i < grid; ++i) {
    sum += cells[i] + cells[(grid - 1) * grid + i];
    if (i > 0 && i < grid - 1) sum += cells[i * grid] + cells[i * grid + grid - 1];
  }
  return sum / (4 * (grid - 1));
}

CellClasses splitCells(const double* values, int count) {
  double sorted[kMaxGrid * kMaxGrid];
  count = std::min(count, kMaxGrid * kMaxGrid);
  std::copy(values, values + count, sorted);
  std::sort(sorted, sorted + count);
  double total = 0.0;
  for (int i = 0; i < count; ++i) total += sorted[i];
  CellClasses best;
  double best_between = -1.0;
  double left = 0.0;
  for (int k = 1; k < count; ++k) {  // dark class = sorted[0..k)
    left += sorted[k - 1];
    const double n0 = k;
    const double n1 = count - k;
    const double m0 = left / n0;
    const double m1 = (total - left) / n1;
    const double between = n0 * n1 * (m1 - m0) * (m1 - m0);
    if (between > best_between) {
      best_between = between;
      best.dark = m0;
      best.bright = m1;
      best.threshold = 0.5 * (sorted[k - 1] + sorted[k]);
    }
  }
  if (count == 1) best.dark = best.bright = best.threshold = sorted[0];
  return best;
}

namespace {
// How far above the dark class the border's mean may lie, as a fraction of the contrast.
constexpr double kMaxBorderLift = 0.3;
}  // namespace

bool readGridCode(const double* cells, int grid, double min_contrast, int max_border_errors, GridCode* code,
                  const double* spread) {
  const CellClasses cls = splitCells(cells, grid * grid);
  if (cls.bright - cls.dark < min_contrast) return false;
  // The border must be dark; a separate threshold halfway between the classes keeps a few noisy cells
  // from moving the split.
  const double thr = 0.5 * (cls.dark + cls.bright);
  int border_errors = 0;
  for (int i = 0; i < grid; ++i) {
    border_errors += cells[i] > thr;                      // top row
    border_errors += cells[(grid - 1) * grid + i] > thr;  // bottom row
    if (i > 0 && i < grid - 1) {
      border_errors += cells[i * grid] > thr;             // left column
      border_errors += cells[i * grid + grid - 1] > thr;  // right column
    }
  }
  if (border_errors > max_border_errors) return false;
  // The border as a whole must be as dark as the marker's dark cells, not a mid-grey that a threshold
  // between the classes happens to put on the dark side (a grey surround mistaken for a border).
  if (borderMean(cells, grid) > cls.dark + kMaxBorderLift * (cls.bright - cls.dark)) return false;
  std::uint64_t bits = 0;
  double margin_sum = 0.0;
  const double half = 0.5 * (cls.bright - cls.dark);
  const int n = grid - 2;
  int mixed = 0;
  for (int r = 1; r <= n; ++r) {
    for (int c = 1; c <= n; ++c) {
      const double v = cells[r * grid + c];
      if (spread && spread[r * grid + c] > half) ++mixed;
      bits = (bits << 1) | (v > thr ? 1u : 0u);
      const double conf = std::min(1.0, std::fabs(v - thr) / half);
      code->confidence[(r - 1) * n + (c - 1)] = conf;
      margin_sum += conf;
    }
  }
  code->bits = bits;
  code->mixed_cells = mixed;
  code->contrast = cls.bright - cls.dark;
  code->bright = cls.bright;
  code->border_errors = border_errors;
  code->margin = margin_sum / (n * n);
  return true;
}

}  // namespace fidpose
