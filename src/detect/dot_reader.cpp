// SPDX-License-Identifier: Apache-2.0
#include "detect/dot_reader.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "detect/decode.hpp"
#include "detect/homography.hpp"
#include "dots/dot_layout.hpp"

namespace fidpose {
namespace {

constexpr int kSamples = 24;              // per side of the rectified interior
constexpr int kFrameGrid = 8;             // the frame is one cell of an 8 x 8 division
constexpr double kInteriorMargin = 0.03;  // of L; the layout leaves 0.095 L between dots and frame
constexpr double kMaxRoundness = 1.3;     // polar moment over a disc's of the same area
constexpr double kMinWhiteLevel = 0.5;    // white parts reach this far from the frame to the quiet zone

// Threshold between the two classes of a set of samples (Otsu over a 64-bin histogram of 0..255).
double otsu(const double* v, int n) {
  int hist[64] = {};
  for (int i = 0; i < n; ++i) hist[std::clamp(static_cast<int>(v[i]) >> 2, 0, 63)]++;
  double total = 0;
  for (int i = 0; i < 64; ++i) total += hist[i] * (i * 4 + 2.0);
  double best = -1, thr = 128;
  double w0 = 0, s0 = 0;
  for (int i = 0; i < 63; ++i) {
    w0 += hist[i];
    s0 += hist[i] * (i * 4 + 2.0);
    const double w1 = n - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    const double m0 = s0 / w0, m1 = (total - s0) / w1;
    const double between = w0 * w1 * (m1 - m0) * (m1 - m0);
    if (between > best) {
      best = between;
      thr = (i + 1) * 4.0;
    }
  }
  return thr;
}

}  // namespace

bool readDotMarker(const ImageView& image, const Point2 quad[4], double min_contrast, int max_dots,
                   DotReading* reading) {
  // The frame: all 28 border cells of an 8 x 8 division must be dark.
  double cells[kFrameGrid * kFrameGrid];
  if (!readCellGrid(image, quad, kFrameGrid, cells)) return false;
  double frame_max = 0.0, frame_sum = 0.0;
  int frame_n = 0;
  for (int r = 0; r < kFrameGrid; ++r) {
    for (int c = 0; c < kFrameGrid; ++c) {
      if (r != 0 && c != 0 && r != kFrameGrid - 1 && c != kFrameGrid - 1) continue;
      frame_max = std::max(frame_max, cells[r * kFrameGrid + c]);
      frame_sum += cells[r * kFrameGrid + c];
      ++frame_n;
    }
  }
  const double frame_mean = frame_sum / frame_n;

  SquareHomography hmap;
  if (!hmap.fit(quad)) return false;
  double s[kSamples * kSamples];
  // The interior less a margin, so that the frame's blurred inner edge stays out: dots keep more than
  // kInteriorMargin from the frame.
  const double lo = kDotFrameWidth + kInteriorMargin;
  const double step = (1.0 - 2.0 * lo) / kSamples;
  for (int r = 0; r < kSamples; ++r) {
    for (int c = 0; c < kSamples; ++c) {
      const Point2 p = hmap.map(lo + (c + 0.5) * step, lo + (r + 0.5) * step);
      s[r * kSamples + c] = sampleBilinear(image, p.x, p.y);
    }
  }
  double vmin = 255, vmax = 0;
  for (double v : s) {
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  if (vmax - vmin < min_contrast) return false;
  const double thr = otsu(s, kSamples * kSamples);
  if (frame_max >= thr) return false;  // a frame cell reads bright: not a frame
  int dark = 0;
  for (double v : s) dark += v < thr;
  // Dots are the minority class: dark dots on white, or white dots on black.
  const bool inverse = dark > kSamples * kSamples / 2;
  if (inverse && frame_mean > thr) return false;
  // Two inks on one paper: the quiet zone is bright, and the white parts (interior or dots) are about as
  // bright as it.
  const double surround = surroundMean(image, quad, kFrameGrid);
  double white_sum = 0.0;
  int white_n = 0;
  for (double v : s) {
    if (v >= thr) {
      white_sum += v;
      ++white_n;
    }
  }
  const double white = white_n ? white_sum / white_n : 0.0;
  if (surround - frame_mean < 0.5 * (vmax - vmin) ||
      white - frame_mean < kMinWhiteLevel * (surround - frame_mean)) {
    return false;
  }

  // Label the dots (4-connected) with an explicit stack.
  std::uint8_t label[kSamples * kSamples];
  for (int i = 0; i < kSamples * kSamples; ++i) label[i] = ((s[i] < thr) != inverse) ? 1 : 0;
  std::int16_t stack[kSamples * kSamples];
  unsigned mask = 0;
  int count = 0;
  // Expected dot area in samples, and the grid positions in sample units.
  const double r_samples = kDotRadius / step;
  const double expected_area = M_PI * r_samples * r_samples;
  const double pitch_samples = kDotPitch / step;
  const double centre = 0.5 * kSamples;
  for (int start = 0; start < kSamples * kSamples; ++start) {
    if (label[start] != 1) continue;
    int top = 0;
    stack[top++] = static_cast<std::int16_t>(start);
    label[start] = 2;
    int area = 0;
    double sx = 0, sy = 0, sxx = 0, syy = 0;
    bool touches_edge = false;
    while (top > 0) {
      const int i = stack[--top];
      const int r = i / kSamples, c = i % kSamples;
      ++area;
      sx += c + 0.5;
      sy += r + 0.5;
      sxx += (c + 0.5) * (c + 0.5);
      syy += (r + 0.5) * (r + 0.5);
      if (r == 0 || c == 0 || r == kSamples - 1 || c == kSamples - 1) touches_edge = true;
      const int nb[4] = {r > 0 ? i - kSamples : -1, r < kSamples - 1 ? i + kSamples : -1, c > 0 ? i - 1 : -1,
                         c < kSamples - 1 ? i + 1 : -1};
      for (int j : nb) {
        if (j >= 0 && label[j] == 1) {
          label[j] = 2;
          stack[top++] = static_cast<std::int16_t>(j);
        }
      }
    }
    // A sliver along the sampled square's edge is the frame's edge showing through (corner error, blur).
    if (touches_edge && area < 0.25 * expected_area) continue;
    if (touches_edge || area < 0.4 * expected_area || area > 2.0 * expected_area) return false;
    // Round: a disc of area A has polar moment A^2 / (2 pi); the sampled disc a little more (each sample
    // adds 1/6 of its own). Blobs of other shapes have more.
    const double mx = sx / area, my = sy / area;
    const double polar = (sxx - area * mx * mx) + (syy - area * my * my);
    if (polar > kMaxRoundness * (area * area / (2.0 * M_PI) + area / 6.0)) return false;
    // Which grid position (col, row in 0..2, row 0 at the top of the square's corner-0 side).
    const double gx = (sx / area - centre) / pitch_samples;
    const double gy = (sy / area - centre) / pitch_samples;
    const int col = static_cast<int>(std::lround(gx));
    const int row = static_cast<int>(std::lround(gy));
    if (col < -1 || col > 1 || row < -1 || row > 1) return false;
    if (std::fabs(gx - col) > 0.25 || std::fabs(gy - row) > 0.25) return false;
    const unsigned b = 1u << ((row + 1) * 3 + (col + 1));
    if (mask & b) return false;
    mask |= b;
    if (++count > max_dots) return false;
  }
  if (count < 1) return false;
  unsigned face = dotLayoutMask(count);
  bool matches = false;
  for (int k = 0; k < 4 && !matches; ++k) {
    matches = face == mask;
    face = rotateDotMask(face);
  }
  if (!matches) return false;

  double margin = 0.0;
  const double half = 0.5 * (vmax - vmin);
  for (double v : s) margin += std::min(1.0, std::fabs(v - thr) / half);
  reading->dots = count;
  reading->inverse = inverse;
  reading->margin = margin / (kSamples * kSamples);
  return true;
}

}  // namespace fidpose
