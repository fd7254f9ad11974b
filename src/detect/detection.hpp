// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/geometry2d.hpp"
#include "dict/dictionary.hpp"
#include "dict/marker_kind.hpp"

namespace fidpose {

/// One detected marker.
///
/// Corners are in pixels, OpenCV's convention. For a dictionary marker they are in the printed order
/// top-left, top-right, bottom-right, bottom-left. A dot marker is rotation-symmetric: its corners go
/// clockwise in the image from an arbitrary start, and the pose stage resolves the order through the map.
struct MarkerDetection {
  MarkerKind kind = MarkerKind::kDictionary;
  DictionaryId dictionary = DictionaryId::DICT_4X4_50;  ///< meaningful for kDictionary only
  int id = -1;
  Point2 corners[4];
  /// Standard deviation of each corner's position, pixels, per axis (the RMS of the two principal
  /// sigmas of the corner's 2x2 covariance from the edge-line fits).
  double corner_sigma_px[4] = {0, 0, 0, 0};
  /// Full 2x2 covariance of each corner (xx, xy, yy), px^2.
  double corner_cov_px2[4][3] = {};
  /// Joint covariance of the eight corner coordinates (x0, y0, x1, y1, x2, y2, x3, y3), px^2: neighbouring
  /// corners share a fitted side, so their errors are correlated. Its 2x2 diagonal blocks are
  /// corner_cov_px2. A corner left at the pixel level has no correlation with the others.
  double corners_cov_px2[8][8] = {};
  /// How clearly the cells were read: the mean over cells of |cell - threshold| / (contrast / 2), in [0, 1].
  double margin = 0.0;
  int corrected_bits = 0;  ///< bit errors corrected by the dictionary match (0 for dot markers)
};

}  // namespace fidpose
