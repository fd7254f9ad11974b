// SPDX-License-Identifier: Apache-2.0
#include "detect/threshold.hpp"

#include <algorithm>
#include <cstring>

namespace fidpose {
namespace {

constexpr int kScaleFactor = 4;  // tiles per side between one scale and the next

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

// out[x] = 1 where in[x] < thr[x], else 0.
void compareRow(const std::uint8_t* __restrict in, const std::uint8_t* __restrict thr,
                std::uint8_t* __restrict out, int w) {
  for (int x = 0; x < w; ++x) out[x] = static_cast<std::uint8_t>(in[x] < thr[x] ? 1 : 0);
}

// 3x3 neighbourhood min/max of a tile grid (edges clamp), separably: rows into `tmp_*`, then columns.
void dilate3x3(const std::uint8_t* __restrict in_min, const std::uint8_t* __restrict in_max,
               std::uint8_t* __restrict out_min, std::uint8_t* __restrict out_max,
               std::uint8_t* __restrict tmp_min, std::uint8_t* __restrict tmp_max, int nx, int ny) {
  for (int ty = 0; ty < ny; ++ty) {
    const std::uint8_t* __restrict a = in_min + ty * nx;
    const std::uint8_t* __restrict b = in_max + ty * nx;
    std::uint8_t* __restrict ta = tmp_min + ty * nx;
    std::uint8_t* __restrict tb = tmp_max + ty * nx;
    if (nx == 1) {
      ta[0] = a[0];
      tb[0] = b[0];
      continue;
    }
    ta[0] = std::min(a[0], a[1]);
    tb[0] = std::max(b[0], b[1]);
    for (int x = 1; x < nx - 1; ++x) {
      ta[x] = std::min(std::min(a[x - 1], a[x]), a[x + 1]);
      tb[x] = std::max(std::max(b[x - 1], b[x]), b[x + 1]);
    }
    ta[nx - 1] = std::min(a[nx - 2], a[nx - 1]);
    tb[nx - 1] = std::max(b[nx - 2], b[nx - 1]);
  }
  for (int ty = 0; ty < ny; ++ty) {
    const int up = std::max(ty - 1, 0) * nx;
    const int mid = ty * nx;
    const int down = std::min(ty + 1, ny - 1) * nx;
    std::uint8_t* oa = out_min + mid;
    std::uint8_t* ob = out_max + mid;
    for (int x = 0; x < nx; ++x) {
      oa[x] = std::min(std::min(tmp_min[up + x], tmp_min[mid + x]), tmp_min[down + x]);
      ob[x] = std::max(std::max(tmp_max[up + x], tmp_max[mid + x]), tmp_max[down + x]);
    }
  }
}

// Min/max of blocks of kScaleFactor x kScaleFactor tiles: rows of blocks reduced vertically into
// `col_*` (element-wise, vectorisable), then across groups of kScaleFactor.
void coarsen(const std::uint8_t* in_min, const std::uint8_t* in_max, int nx, int ny, std::uint8_t* out_min,
             std::uint8_t* out_max, int cx, int cy, std::uint8_t* __restrict col_min,
             std::uint8_t* __restrict col_max) {
  for (int ty = 0; ty < cy; ++ty) {
    const int y0 = ty * kScaleFactor;
    const int y1 = std::min(y0 + kScaleFactor, ny);
    std::memcpy(col_min, in_min + y0 * nx, static_cast<std::size_t>(nx));
    std::memcpy(col_max, in_max + y0 * nx, static_cast<std::size_t>(nx));
    for (int y = y0 + 1; y < y1; ++y) {
      const std::uint8_t* __restrict a = in_min + y * nx;
      const std::uint8_t* __restrict b = in_max + y * nx;
      for (int x = 0; x < nx; ++x) {
        col_min[x] = std::min(col_min[x], a[x]);
        col_max[x] = std::max(col_max[x], b[x]);
      }
    }
    for (int tx = 0; tx < cx; ++tx) {
      const int x1 = std::min((tx + 1) * kScaleFactor, nx);
      std::uint8_t lo = 255;
      std::uint8_t hi = 0;
      for (int x = tx * kScaleFactor; x < x1; ++x) {
        lo = std::min(lo, col_min[x]);
        hi = std::max(hi, col_max[x]);
      }
      out_min[ty * cx + tx] = lo;
      out_max[ty * cx + tx] = hi;
    }
  }
}

}  // namespace

bool AdaptiveThreshold::init(int max_width, int max_height, int tile_px, int min_contrast) {
  if (max_width <= 0 || max_height <= 0 || tile_px < 2 || tile_px > 32 || min_contrast < 1 ||
      min_contrast > 255) {
    return false;
  }
  tile_ = tile_px;
  min_contrast_ = min_contrast;
  max_tiles_x_ = ceilDiv(max_width, tile_);
  max_tiles_y_ = ceilDiv(max_height, tile_);
  out_stride_ = (max_width + 2 + 15) / 16 * 16;
  binary_.allocate(static_cast<std::size_t>(out_stride_) * static_cast<std::size_t>(max_height + 2));
  binary_.resizeUninitialized(binary_.capacity());
  int nx = max_tiles_x_;
  int ny = max_tiles_y_;
  for (int s = 0; s < 3; ++s) {
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    for (FixedVector<std::uint8_t>* v : {&min_[s], &max_[s], &lmin_[s], &lmax_[s]}) {
      v->allocate(n);
      v->resizeUninitialized(n);
    }
    nx = ceilDiv(nx, kScaleFactor);
    ny = ceilDiv(ny, kScaleFactor);
  }
  threshold_.allocate(static_cast<std::size_t>(max_tiles_x_) * static_cast<std::size_t>(max_tiles_y_));
  tile_level_.allocate(static_cast<std::size_t>(max_tiles_x_));
  coarse_level_.allocate(min_[1].capacity());
  coarse_level_.resizeUninitialized(coarse_level_.capacity());
  tmp_min_.allocate(threshold_.capacity());
  tmp_max_.allocate(threshold_.capacity());
  threshold_.resizeUninitialized(threshold_.capacity());
  for (FixedVector<std::uint8_t>* v : {&col_min_, &col_max_, &row_threshold_}) {
    v->allocate(static_cast<std::size_t>(max_width));
    v->resizeUninitialized(v->capacity());
  }
  return true;
}

void AdaptiveThreshold::tileMinMax(const ImageView& image) {
  const int w = image.width;
  for (int ty = 0; ty < tiles_y_; ++ty) {
    const int y0 = ty * tile_;
    const int y1 = std::min(y0 + tile_, image.height);
    std::uint8_t* __restrict cmin = col_min_.data();
    std::uint8_t* __restrict cmax = col_max_.data();
    std::memcpy(cmin, image.row(y0), static_cast<std::size_t>(w));
    std::memcpy(cmax, image.row(y0), static_cast<std::size_t>(w));
    for (int y = y0 + 1; y < y1; ++y) {
      const std::uint8_t* __restrict r = image.row(y);
      for (int x = 0; x < w; ++x) {
        cmin[x] = std::min(cmin[x], r[x]);
        cmax[x] = std::max(cmax[x], r[x]);
      }
    }
    std::uint8_t* __restrict tmin = min_[0].data() + ty * tiles_x_;
    std::uint8_t* __restrict tmax = max_[0].data() + ty * tiles_x_;
    int tx = 0;
    if (tile_ == 4) {  // the default: an unrolled reduction over the full tiles
      for (; (tx + 1) * 4 <= w; ++tx) {
        const std::uint8_t* a = cmin + 4 * tx;
        const std::uint8_t* b = cmax + 4 * tx;
        tmin[tx] = std::min(std::min(a[0], a[1]), std::min(a[2], a[3]));
        tmax[tx] = std::max(std::max(b[0], b[1]), std::max(b[2], b[3]));
      }
    }
    for (; tx < tiles_x_; ++tx) {
      const int x0 = tx * tile_;
      const int x1 = std::min(x0 + tile_, w);
      std::uint8_t lo = 255;
      std::uint8_t hi = 0;
      for (int x = x0; x < x1; ++x) {
        lo = std::min(lo, cmin[x]);
        hi = std::max(hi, cmax[x]);
      }
      tmin[tx] = lo;
      tmax[tx] = hi;
    }
  }
}

void AdaptiveThreshold::buildThresholds() {
  int nx[3];
  int ny[3];
  nx[0] = tiles_x_;
  ny[0] = tiles_y_;
  for (int s = 1; s < 3; ++s) {
    nx[s] = ceilDiv(nx[s - 1], kScaleFactor);
    ny[s] = ceilDiv(ny[s - 1], kScaleFactor);
    coarsen(min_[s - 1].data(), max_[s - 1].data(), nx[s - 1], ny[s - 1], min_[s].data(), max_[s].data(),
            nx[s], ny[s], col_min_.data(), col_max_.data());
  }
  for (int s = 0; s < 3; ++s) {
    dilate3x3(min_[s].data(), max_[s].data(), lmin_[s].data(), lmax_[s].data(), tmp_min_.data(),
              tmp_max_.data(), nx[s], ny[s]);
  }
  // Decision level of each scale-1 tile for the uniform tiles inside it: the mid-point of the finest
  // coarser scale with contrast, lowered by min_contrast / 2 so that only tiles clearly on the dark side
  // become dark; -1 where no scale has contrast (everything bright).
  std::int16_t* coarse = coarse_level_.data();
  for (int cy = 0; cy < ny[1]; ++cy) {
    for (int cx = 0; cx < nx[1]; ++cx) {
      int level = -1;
      for (int s = 1, x = cx, y = cy; s < 3; ++s, x /= kScaleFactor, y /= kScaleFactor) {
        const int lo = lmin_[s][static_cast<std::size_t>(y * nx[s] + x)];
        const int hi = lmax_[s][static_cast<std::size_t>(y * nx[s] + x)];
        if (hi - lo >= min_contrast_) {
          level = (lo + hi + 1) / 2 - min_contrast_ / 2;
          break;
        }
      }
      coarse[cy * nx[1] + cx] = static_cast<std::int16_t>(level);
    }
  }
  // A tile whose neighbourhood has contrast: pixels below the mid-point are dark. A uniform tile is dark
  // or bright as a whole (threshold 255 or 0) by its own mid-level against the coarse decision level;
  // deciding per pixel would cut the noise of a flat area into speckle.
  const int c = min_contrast_;
  for (int ty = 0; ty < tiles_y_; ++ty) {
    const std::uint8_t* __restrict lo = lmin_[0].data() + ty * tiles_x_;
    const std::uint8_t* __restrict hi = lmax_[0].data() + ty * tiles_x_;
    const std::uint8_t* __restrict own_lo = min_[0].data() + ty * tiles_x_;
    const std::uint8_t* __restrict own_hi = max_[0].data() + ty * tiles_x_;
    // The coarse decision level of each tile of this row, spread out so the loop below is element-wise
    // (clamped to 0..255: a level below 0, no contrast anywhere, makes nothing dark).
    const std::int16_t* crow = coarse + (ty / kScaleFactor) * nx[1];
    std::uint8_t* __restrict level = tile_level_.data();
    // (Byte stores may alias any member: loop bounds are kept in locals so the loops vectorise.)
    const int ntx = tiles_x_;
    if (ty % kScaleFactor == 0) {  // the same for the kScaleFactor tile rows of one coarse row
      for (int tx = 0; tx < ntx; ++tx) {
        level[tx] = static_cast<std::uint8_t>(std::clamp<int>(crow[tx / kScaleFactor], 0, 255));
      }
    }
    std::uint8_t* __restrict out = threshold_.data() + ty * ntx;
    const std::uint8_t cmin = static_cast<std::uint8_t>(c);
    for (int tx = 0; tx < ntx; ++tx) {
      const std::uint8_t l = lo[tx], h = hi[tx];
      const std::uint8_t avg = static_cast<std::uint8_t>((l + h + 1) >> 1);
      const std::uint8_t mid = static_cast<std::uint8_t>((own_lo[tx] + own_hi[tx]) >> 1);
      const std::uint8_t uniform = mid < level[tx] ? 255 : 0;
      out[tx] = static_cast<std::uint8_t>(h - l) >= cmin ? avg : uniform;
    }
  }
}

void AdaptiveThreshold::apply(const ImageView& image) { apply(image, {0, 0, image.width, image.height}); }

void AdaptiveThreshold::apply(const ImageView& image, const PixelRect& region) {
  // The statistics window: the region grown to whole blocks of the coarsest scale, plus one block each
  // side (clamped to the image). Tiles, blocks and their 3x3 neighbourhoods then match the whole image's
  // for every tile of the region; the window's own edges, where the dilation clamps differently, are
  // more than one block away from them.
  const int block = tile_ * kScaleFactor * kScaleFactor;
  const int rx1 = region.x0 + region.width;
  const int ry1 = region.y0 + region.height;
  const int wx0 = std::max(region.x0 / block - 1, 0) * block;
  const int wy0 = std::max(region.y0 / block - 1, 0) * block;
  const int wx1 = std::min(((rx1 - 1) / block + 2) * block, image.width);
  const int wy1 = std::min(((ry1 - 1) / block + 2) * block, image.height);
  const ImageView window{image.data + wy0 * image.stride + wx0, wx1 - wx0, wy1 - wy0, image.stride};
  tiles_x_ = ceilDiv(window.width, tile_);
  tiles_y_ = ceilDiv(window.height, tile_);
  tileMinMax(window);
  buildThresholds();

  const int w = region.width;
  const int h = region.height;
  std::uint8_t* out = binary_.data();
  // Zero frame: first and last rows, first and last column of each row.
  std::memset(out, 0, static_cast<std::size_t>(w + 2));
  std::memset(out + (h + 1) * out_stride_, 0, static_cast<std::size_t>(w + 2));
  // Region columns in window coordinates; the thresholds are spread from the start of the first tile.
  const int cx0 = region.x0 - wx0;
  const int tx0 = cx0 / tile_;
  const int lead = cx0 - tx0 * tile_;
  const int spread = lead + w;
  std::uint8_t* thr_row = row_threshold_.data();
  const int ty_first = (region.y0 - wy0) / tile_;
  const int ty_last = (ry1 - 1 - wy0) / tile_;
  for (int ty = ty_first; ty <= ty_last; ++ty) {
    // Spread the tile thresholds over a row of pixels (one store per pixel, no call per tile).
    const std::uint8_t* __restrict t = threshold_.data() + ty * tiles_x_ + tx0;
    int x = 0;
    if (tile_ == 4) {
      for (int tx = 0; (tx + 1) * 4 <= spread; ++tx, x += 4) {
        const std::uint32_t v = t[tx] * 0x01010101u;
        std::memcpy(thr_row + x, &v, 4);
      }
    }
    for (; x < spread; ++x) thr_row[x] = t[x / tile_];
    const int y0 = std::max(wy0 + ty * tile_, region.y0);
    const int y1 = std::min(wy0 + (ty + 1) * tile_, ry1);
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* src = image.row(y) + region.x0;
      std::uint8_t* dst = out + (y - region.y0 + 1) * out_stride_;
      dst[0] = 0;
      dst[w + 1] = 0;
      compareRow(src, thr_row + lead, dst + 1, w);
    }
  }
}

}  // namespace fidpose
