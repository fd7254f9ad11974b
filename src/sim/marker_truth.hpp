// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "camera/pinhole_radtan.hpp"
#include "core/geometry2d.hpp"
#include "sim/scene.hpp"

namespace fidpose {

/// Exact ground truth of one marker as rendered.
struct MarkerTruth {
  int index = -1;  ///< index of the marker in Scene::markers
  MarkerStyle style = MarkerStyle::kCoded;
  DictionaryId dictionary = DictionaryId::DICT_6X6_250;
  int id = 0;  ///< dictionary id or dot count
  /// Projected outer corners of the black square (side L), pixels, OpenCV convention, in the printed
  /// order TL, TR, BR, BL (marker frame points (-L/2, L/2), (L/2, L/2), (L/2, -L/2), (-L/2, -L/2)).
  Point2 corners[4];
  /// Projected inner corners of the black border (coded: side n/(n+2) L; dots: the frame's inner square,
  /// side (1 - 2 kDotFrameWidth) L), same order.
  Point2 inner_corners[4];
  bool in_front = false;  ///< all four outer corners have z > 0 in the camera frame
  bool inside = false;    ///< all four outer corners lie within [0, width-1] x [0, height-1]
  bool visible = false;   ///< in_front && inside
  /// Smallest distance of an outer corner to the image border, pixels (negative when outside).
  double border_margin_px = 0.0;
  double side_px = 0.0;  ///< mean length of the four projected sides, pixels
  /// Angle between the marker normal (+z of M) and the line of sight from the marker centre to the
  /// camera, radians (0 = facing the camera).
  double view_angle_rad = 0.0;
  double distance_m = 0.0;  ///< distance from the camera centre to the marker centre, metres
};

/// Computes the ground truth of `marker` (index `index`) seen by `camera`, without rendering.
MarkerTruth markerTruth(const MarkerItem& marker, int index, const PinholeRadtan& camera);

/// The cell grid size of a marker: n + 2 for a coded marker of an n x n dictionary, 8 for dot markers.
int markerGridCells(const MarkerItem& marker);

}  // namespace fidpose
