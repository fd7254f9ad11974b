// SPDX-License-Identifier: Apache-2.0
#pragma once
// The pixels an edge fit (edge_refine.cpp) reads: the band of a side across its current line, in the image
// (PixelBand) or, for a side straight in a side frame, along its curve in the image (FrameBand). Each
// calls f(q, value, n, dir) per pixel with q the pixel relative to the side's middle m, its value as the
// fit reads it, and the current line's normal and direction; the line is n0 turned by theta, moved by rho.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "detect/edge_refine.hpp"
#include "detect/side_frame.hpp"
#include "detect/undistortion_map.hpp"

namespace fidpose::edge_band {

// A pixel's value as the fit reads it: through the tone curve's inverse when there is one.
inline double level(const EdgeFitParams& p, std::uint8_t grey) {
  return p.tone != nullptr ? static_cast<double>(p.tone[grey]) : static_cast<double>(grey);
}

// The current line: the normal n0 turned by theta, through m moved by rho along it; and whether the band
// is walked by columns (the line nearer horizontal) or by rows.
struct CurrentLine {
  Point2 n, dir, m_line;
  bool horizontal;
  CurrentLine(Point2 n0, Point2 m, double theta, double rho) {
    const double ct = std::cos(theta), st = std::sin(theta);
    n = {ct * n0.x - st * n0.y, st * n0.x + ct * n0.y};
    dir = {-n.y, n.x};
    m_line = m + rho * n;
    horizontal = std::fabs(dir.x) >= std::fabs(dir.y);
  }
};

// The columns (rows) between the band's ends e0 and e1 along the walking axis, within 0..limit. False when
// there are none.
inline bool walkRange(const CurrentLine& line, Point2 e0, Point2 e1, int limit, int* first, int* last) {
  const double lo = line.horizontal ? std::min(e0.x, e1.x) : std::min(e0.y, e1.y);
  const double hi = line.horizontal ? std::max(e0.x, e1.x) : std::max(e0.y, e1.y);
  *first = std::max(static_cast<int>(std::ceil(lo)), 0);
  *last = std::min(static_cast<int>(std::floor(hi)), limit);
  return *last >= *first;
}

template <typename F>
void forEachPixel(const ImageView& img, Point2 a, Point2 d, Point2 n0, Point2 m, double length,
                  const EdgeFitParams& p, double theta, double rho, F&& f) {
  const CurrentLine line(n0, m, theta, rho);
  const Point2 n = line.n, dir = line.dir, m_line = line.m_line;
  const bool horizontal = line.horizontal;
  const double t0 = p.corner_gap_px;
  const double t1 = length - p.corner_gap_px;
  int first = 0, last = 0;
  if (!walkRange(line, a + t0 * d, a + t1 * d, horizontal ? img.width - 1 : img.height - 1, &first, &last)) {
    return;
  }
  const int count = last - first + 1;
  const int stride = (count + p.max_columns - 1) / p.max_columns;
  const double across = horizontal ? std::fabs(n.y) : std::fabs(n.x);  // |d(u)/d(y or x)|
  if (across < 1e-6) return;
  const double reach = p.band_px / across;
  for (int k = first; k <= last; k += stride) {
    // Where the current line crosses this column (row).
    double centre;
    if (horizontal) {
      centre = m_line.y - (k - m_line.x) * n.x / n.y;
    } else {
      centre = m_line.x - (k - m_line.y) * n.y / n.x;
    }
    const int j0 = std::max(static_cast<int>(std::ceil(centre - reach)), 0);
    const int j1 =
        std::min(static_cast<int>(std::floor(centre + reach)), horizontal ? img.height - 1 : img.width - 1);
    for (int j = j0; j <= j1; ++j) {
      const int x = horizontal ? k : j;
      const int y = horizontal ? j : k;
      const Point2 q = {x - m.x, y - m.y};
      const double along = dot(q, d) + 0.5 * length;
      if (along < t0 || along > t1) continue;
      f(q, level(p, img.at(x, y)), n, dir);
    }
  }
}

// The pixels of a straight edge's band in the image.
struct PixelBand {
  const ImageView& img;
  Point2 a, d, n0, m;
  double length;
  const EdgeFitParams& p;
  template <typename F>
  void operator()(double theta, double rho, F&& f) const {
    forEachPixel(img, a, d, n0, m, length, p, theta, rho, f);
  }
};

// The pixels of an edge that is straight in a side frame: the band follows its curve in the image. The
// line and a, d, n0, m are in frame coordinates; so is the q handed to f (frame point - m).
template <typename F>
void forEachFramePixel(const ImageView& img, const UndistortionMap& map, const SideFrame& frame, Point2 a,
                       Point2 d, Point2 n0, Point2 m, double length, const EdgeFitParams& p, double theta,
                       double rho, F&& f) {
  const CurrentLine line(n0, m, theta, rho);
  const Point2 n = line.n, dir = line.dir, m_line = line.m_line;
  const bool horizontal = line.horizontal;
  const double t0 = p.corner_gap_px;
  const double t1 = length - p.corner_gap_px;
  // The band's ends in the image.
  Point2 e0, e1;
  double unused[2][2];
  if (!map.distort(frame.toNormalized(a + t0 * d), &e0, unused) ||
      !map.distort(frame.toNormalized(a + t1 * d), &e1, unused)) {
    return;
  }
  const int cross_limit = horizontal ? img.height - 1 : img.width - 1;
  int first = 0, last = 0;
  if (!walkRange(line, e0, e1, horizontal ? img.width - 1 : img.height - 1, &first, &last) ||
      cross_limit < 1) {
    return;
  }
  const int count = last - first + 1;
  const int stride = (count + p.max_columns - 1) / p.max_columns;
  // Frame point of pixel (k, j) of the column (row) k.
  const auto framePoint = [&](int k, int j, Point2* r) {
    Point2 xn;
    if (!map.at(horizontal ? k : j, horizontal ? j : k, &xn)) return false;
    *r = frame.fromNormalized(xn);
    return true;
  };
  const double span = horizontal ? e1.x - e0.x : e1.y - e0.y;
  for (int k = first; k <= last; k += stride) {
    // Where the line crosses this column (row) in the image: from the chord between the band's ends, Newton
    // steps on the signed distance tabulated at the pixel centres (linear between them). The curve lies
    // within a pixel or two of the chord, so a few steps bracket it.
    const double t = std::fabs(span) > 1e-9 ? (k - (horizontal ? e0.x : e0.y)) / span : 0.0;
    double centre = horizontal ? e0.y + t * (e1.y - e0.y) : e0.x + t * (e1.x - e0.x);
    double slope = 0.0;
    bool located = false;
    for (int it = 0; it < 4; ++it) {
      if (!(std::fabs(centre) < 1e9)) break;
      const int j0 = std::clamp(static_cast<int>(std::floor(centre)), 0, cross_limit - 1);
      Point2 r0, r1;
      if (!framePoint(k, j0, &r0) || !framePoint(k, j0 + 1, &r1)) break;
      const double u0 = dot(n, r0 - m_line);
      slope = dot(n, r1 - m_line) - u0;
      if (std::fabs(slope) < 1e-6) break;
      centre = j0 - u0 / slope;
      located = true;
      if (centre >= j0 && centre <= j0 + 1) break;
    }
    if (!located) continue;
    const double reach = p.band_px / std::fabs(slope);
    const int j0 = std::max(static_cast<int>(std::ceil(centre - reach)), 0);
    const int j1 = std::min(static_cast<int>(std::floor(centre + reach)), cross_limit);
    for (int j = j0; j <= j1; ++j) {
      Point2 r;
      if (!framePoint(k, j, &r)) continue;
      const Point2 q = r - m;
      const double along = dot(q, d) + 0.5 * length;
      if (along < t0 || along > t1) continue;
      f(q, level(p, horizontal ? img.at(k, j) : img.at(j, k)), n, dir);
    }
  }
}

struct FrameBand {
  const ImageView& img;
  const UndistortionMap& map;
  const SideFrame& frame;
  Point2 a, d, n0, m;
  double length;
  const EdgeFitParams& p;
  template <typename F>
  void operator()(double theta, double rho, F&& f) const {
    forEachFramePixel(img, map, frame, a, d, n0, m, length, p, theta, rho, f);
  }
};

}  // namespace fidpose::edge_band
