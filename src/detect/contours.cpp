// SPDX-License-Identifier: Apache-2.0
#include "detect/contours.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace fidpose {
namespace {

// Neighbour directions, counter-clockwise on screen (y down): E, NE, N, NW, W, SW, S, SE.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, -1, -1, -1, 0, 1, 1, 1};
constexpr std::uint8_t kBorder = 2;
constexpr std::uint8_t kBorderRightOpen = 3;

// Distinct pixels of a short contour (a pixel may be visited more than once by the chain).
int distinctPixels(const ContourPoint* p, int n) {
  int distinct = 0;
  for (int i = 0; i < n; ++i) {
    bool seen = false;
    for (int j = 0; j < i && !seen; ++j) seen = p[j].x == p[i].x && p[j].y == p[i].y;
    if (!seen) ++distinct;
  }
  return distinct;
}

}  // namespace

bool ContourTracer::init(int max_points) {
  if (max_points < 4) return false;
  points_.allocate(static_cast<std::size_t>(max_points));
  return true;
}

int ContourTracer::follow(std::uint8_t* bin, std::ptrdiff_t stride, int x, int y, int from_dir) {
  // Neighbour offsets in the buffer, in the order of kDx/kDy.
  const std::ptrdiff_t off[8] = {1, 1 - stride, -stride, -1 - stride, -1, -1 + stride, stride, 1 + stride};
  ContourPoint* const out = points_.data();
  const int capacity = static_cast<int>(points_.capacity());
  int count = 0;
  std::uint8_t* const start = bin + y * stride + x;

  // Step 3.1: clockwise from the direction we came from, the first non-zero neighbour.
  int first_dir = -1;
  for (int k = 0; k < 8; ++k) {
    const int d = (from_dir - k + 8) & 7;
    if (start[off[d]] != 0) {
      first_dir = d;
      break;
    }
  }
  if (first_dir < 0) {  // an isolated pixel
    *start = kBorderRightOpen;
    out[0] = {x + offset_x_, y + offset_y_};
    points_.resizeUninitialized(1);
    return 1;
  }
  const std::uint8_t* const p1 = start + off[first_dir];
  std::uint8_t* p3 = start;
  int x3 = x;
  int y3 = y;
  int dir2 = first_dir;  // direction from p3 to the previous pixel
  for (;;) {
    // Step 3.3: counter-clockwise from the element after the previous pixel, the next non-zero one.
    bool right_examined_zero = false;
    int d = dir2;
    int found = dir2;
    for (int k = 0; k < 8; ++k) {
      d = (d + 1) & 7;
      if (p3[off[d]] != 0) {
        found = d;
        break;
      }
      right_examined_zero |= d == 0;
    }
    // Step 3.4: label the current pixel.
    if (right_examined_zero) {
      *p3 = kBorderRightOpen;
    } else if (*p3 == 1) {
      *p3 = kBorder;
    }
    // Past the capacity the border is still followed to its end, so that all its pixels are labelled.
    if (count < capacity) out[count] = {x3 + offset_x_, y3 + offset_y_};
    ++count;
    std::uint8_t* const p4 = p3 + off[found];
    // Step 3.5: back at the start, about to repeat the first move.
    if (p4 == start && p3 == p1) break;
    dir2 = (found + 4) & 7;
    p3 = p4;
    x3 += kDx[found];
    y3 += kDy[found];
  }
  points_.resizeUninitialized(static_cast<std::size_t>(std::min(count, capacity)));
  return count > capacity ? -1 : count;
}

ContourStats ContourTracer::trace(std::uint8_t* bin, std::ptrdiff_t stride, int width, int height,
                                  int min_region_px, ContourSink sink, void* context, int offset_x,
                                  int offset_y) {
  ContourStats stats;
  offset_x_ = offset_x - 1;
  offset_y_ = offset_y - 1;
  constexpr std::uint64_t kLowBits = 0x0101010101010101ULL;
  bool stop = false;
  // Starts a border at pixel x of row y when Suzuki's conditions hold there.
  auto visit = [&](std::uint8_t* row, int x, int y) {
    const std::uint8_t v = row[x];
    if (v == 1 && row[x - 1] == 0) {
      const int n = follow(bin, stride, x, y, 4);
      if (n < 0) {
        ++stats.abandoned;
      } else if (static_cast<std::int64_t>(n) <= 4 * static_cast<std::int64_t>(min_region_px) &&
                 distinctPixels(points_.data(), n) < min_region_px) {
        ++stats.small_regions;
      } else {
        ++stats.outer;
        if (!sink(context, points_.data(), n)) stop = true;
      }
    } else if ((v == 1 || v == kBorder) && row[x + 1] == 0) {
      follow(bin, stride, x, y, 0);
      ++stats.holes;
    }
  };
  for (int y = 1; y <= height && !stop; ++y) {
    std::uint8_t* row = bin + y * stride;
    int x = 1;
    while (x <= width && !stop) {
      if (x + 16 <= width + 1) {
        // Nothing to do for pixels x..x+15 when bytes x-1..x+16 are all zero or all non-zero.
        std::uint64_t wa, wb;
        std::memcpy(&wa, row + x, 8);
        std::memcpy(&wb, row + x + 8, 8);
        const std::uint64_t na = (wa | (wa >> 1)) & kLowBits;  // labels are 0..3
        const std::uint64_t nb = (wb | (wb >> 1)) & kLowBits;
        const bool left = row[x - 1] != 0;
        const bool right = row[x + 16] != 0;
        if (((na | nb) == 0 && !left && !right) || ((na & nb) == kLowBits && left && right)) {
          x += 16;
          continue;
        }
      }
      if (x + 8 <= width + 1) {
        // Only non-zero pixels next to a zero one can start a border: find them among x..x+7.
        std::uint64_t w0, w1, w2;
        std::memcpy(&w0, row + x - 1, 8);
        std::memcpy(&w1, row + x, 8);
        std::memcpy(&w2, row + x + 1, 8);
        const std::uint64_t n0 = (w0 | (w0 >> 1)) & kLowBits;
        const std::uint64_t n1 = (w1 | (w1 >> 1)) & kLowBits;
        const std::uint64_t n2 = (w2 | (w2 >> 1)) & kLowBits;
        // Tracing relabels pixels (1 -> 2, 3) but never changes which are zero, so the mask stays valid.
        std::uint64_t candidates = ((n0 ^ n1) | (n1 ^ n2)) & n1;
        while (candidates != 0 && !stop) {
          visit(row, x + std::countr_zero(candidates) / 8, y);
          candidates &= candidates - 1;
        }
        x += 8;
        continue;
      }
      visit(row, x, y);
      ++x;
    }
  }
  return stats;
}

}  // namespace fidpose
