// SPDX-License-Identifier: Apache-2.0
#include "sim/coverage_rasterizer.hpp"

#include <algorithm>
#include <cmath>

namespace fidpose {

// Accumulation space: u = x + 1/2, v = y + 1/2, so pixel (i, j) is the unit square [i, i+1] x [j, j+1].
// A directed piece of an edge inside one pixel row with height dv adds, to every pixel of that row, the
// part of dv's strip that lies right of the piece; acc[k] holds the difference between pixel k's coverage
// and pixel k-1's, so the coverage is the running sum along the row (resolve).

void CoverageRasterizer::init(int max_width, int max_height) {
  max_width_ = std::max(max_width, 1);
  max_height_ = std::max(max_height, 1);
  const auto n = static_cast<std::size_t>(max_width_ + 2) * static_cast<std::size_t>(max_height_);
  acc0_.allocate(n);
  acc1_.allocate(n);
  acc0_.resizeUninitialized(n);
  acc1_.resizeUninitialized(n);
  std::fill(acc0_.begin(), acc0_.end(), 0.0);
  std::fill(acc1_.begin(), acc1_.end(), 0.0);
  setSize(max_width_, max_height_);
}

void CoverageRasterizer::resetBounds() {
  x_min_ = acc_width_;
  x_max_ = -1;
  y_min_ = height_;
  y_max_ = -1;
}

void CoverageRasterizer::setSize(int width, int height) {
  if (touched()) resolve([](int, int, double, double) {});
  width_ = std::clamp(width, 1, max_width_);
  height_ = std::clamp(height, 1, max_height_);
  acc_width_ = width_ + 2;
  resetBounds();
}

void CoverageRasterizer::addSegment(Point2 a, Point2 b, double w0, double w1) {
  const double u0 = a.x + 0.5, v0 = a.y + 0.5, u1 = b.x + 0.5, v1 = b.y + 0.5;
  if (!(std::isfinite(u0) && std::isfinite(v0) && std::isfinite(u1) && std::isfinite(v1))) return;
  if (v0 == v1) return;  // horizontal: no area to its right
  const double h = static_cast<double>(height_);
  const double v_lo = std::max(std::min(v0, v1), 0.0);
  const double v_hi = std::min(std::max(v0, v1), h);
  if (v_lo >= v_hi) return;
  // Downward edges (v increasing) subtract: a contour of positive shoelace area gets positive coverage.
  const double dir = v1 > v0 ? -1.0 : 1.0;
  const double du_dv = (u1 - u0) / (v1 - v0);
  const int row_first = static_cast<int>(std::floor(v_lo));
  const int row_last = std::min(static_cast<int>(std::ceil(v_hi)) - 1, height_ - 1);
  for (int row = row_first; row <= row_last; ++row) {
    const double va = std::max(v_lo, static_cast<double>(row));
    const double vb = std::min(v_hi, static_cast<double>(row + 1));
    if (vb <= va) continue;
    const double ua = u0 + (va - v0) * du_dv;
    const double ub = u0 + (vb - v0) * du_dv;
    addRowPiece(row, ua, ub, dir * (vb - va), w0, w1);
  }
}

void CoverageRasterizer::addRowPiece(int row, double u0, double u1, double dv, double w0, double w1) {
  // Split at u = 0 and u = width: what lies left of the image covers every pixel of the row (a vertical
  // piece at u = 0); what lies right covers none (a vertical piece at u = width, outside).
  const double w = static_cast<double>(width_);
  double lo = std::min(u0, u1);
  double hi = std::max(u0, u1);
  const double span = hi - lo;
  if (span <= 0.0) {
    addCellPiece(row, std::clamp(lo, 0.0, w), std::clamp(lo, 0.0, w), dv, w0, w1);
    return;
  }
  if (lo < 0.0) {
    const double part = (std::min(hi, 0.0) - lo) / span;
    addCellPiece(row, 0.0, 0.0, dv * part, w0, w1);
    lo = 0.0;
  }
  if (hi > w) {
    const double part = (hi - std::max(lo, w)) / span;
    addCellPiece(row, w, w, dv * part, w0, w1);
    hi = w;
  }
  if (hi <= lo) return;
  const double dv_per_u = dv / span;
  int k = static_cast<int>(std::floor(lo));
  double a = lo;
  while (a < hi) {
    const double b = std::min(hi, static_cast<double>(k + 1));
    if (b > a) addCellPiece(row, a, b, dv_per_u * (b - a), w0, w1);
    a = b;
    ++k;
  }
}

void CoverageRasterizer::addCellPiece(int row, double u0, double u1, double dv, double w0, double w1) {
  const double mid = 0.5 * (u0 + u1);
  int k = static_cast<int>(std::floor(std::min(u0, u1)));
  k = std::clamp(k, 0, width_);
  const double frac = std::clamp(mid - k, 0.0, 1.0);
  const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(row) * acc_width_ + k;
  const double inside = dv * (1.0 - frac);
  const double beyond = dv * frac;
  acc0_[at] += w0 * inside;
  acc0_[at + 1] += w0 * beyond;
  acc1_[at] += w1 * inside;
  acc1_[at + 1] += w1 * beyond;
  x_min_ = std::min(x_min_, k);
  x_max_ = std::max(x_max_, k);
  y_min_ = std::min(y_min_, row);
  y_max_ = std::max(y_max_, row);
}

}  // namespace fidpose
