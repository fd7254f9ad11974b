// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/geometry2d.hpp"
#include "image/image_view.hpp"

namespace fidpose {

/// Largest cell grid read from a quad: 7x7 interior plus the border.
inline constexpr int kMaxGrid = 9;

/// Mean grey of each cell of a `grid` x `grid` division of the quad (corners clockwise on screen, corner 0
/// first), row-major from corner 0: row r runs parallel to side 0-1. Each cell is sampled at 3x3 points of
/// its central half, so that blur from neighbouring cells stays out. False for a degenerate quad.
/// When `spread` is not null it receives each cell's range (max - min) of its 3x3 samples: a printed cell
/// is uniform, a cell crossed by an edge is not.
bool readCellGrid(const ImageView& image, const Point2 quad[4], int grid, double* cells,
                  double* spread = nullptr);

/// Mean grey of a ring half a cell outside the quad (a `grid` x `grid` division), sampled at each cell's
/// position along the four sides: the marker's quiet zone.
double surroundMean(const ImageView& image, const Point2 quad[4], int grid);

/// Mean of the border cells of a `grid` x `grid` cell reading.
double borderMean(const double* cells, int grid);

/// A two-class split of cell values (Otsu 1979) with the class means.
struct CellClasses {
  double threshold = 0.0;
  double dark = 0.0;
  double bright = 0.0;
};

/// Otsu's threshold over `count` (<= kMaxGrid^2) values.
CellClasses splitCells(const double* values, int count);

/// A coded marker's reading: interior bits (MSB = first cell, 1 = white) and quality.
struct GridCode {
  std::uint64_t bits = 0;
  int border_errors = 0;  ///< border cells read white
  double contrast = 0.0;  ///< bright minus dark class mean of the cells, grey levels
  double bright = 0.0;    ///< bright class mean of the cells, grey levels
  int mixed_cells = 0;    ///< interior cells that are not uniform (an edge crosses them)
  double margin = 0.0;  ///< mean over interior cells of |v - threshold| / ((bright - dark) / 2), clipped to 1
  /// Per interior cell in code order (index 0 = the most significant bit): |v - threshold| / half contrast,
  /// clipped to 1. How sure each bit is.
  double confidence[(kMaxGrid - 2) * (kMaxGrid - 2)] = {};
};

/// Reads the interior code of a coded marker from its cell grid (`grid` = marker_size + 2). False when the
/// cells lack `min_contrast` between the classes or more than `max_border_errors` border cells are white.
/// `spread` (optional) is readCellGrid's per-cell range; interior cells whose range exceeds half the
/// contrast are counted in GridCode::mixed_cells.
bool readGridCode(const double* cells, int grid, double min_contrast, int max_border_errors, GridCode* code,
                  const double* spread = nullptr);

}  // namespace fidpose
