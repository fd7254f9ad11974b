// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "core/geometry2d.hpp"
#include "detect/contours.hpp"

namespace fidpose {

/// A candidate quadrilateral: four corners clockwise on screen (y down), pixel coordinates.
struct Quad {
  Point2 corners[4];
  double perimeter_px = 0.0;
};

/// Limits a contour must meet to become a quad candidate.
struct QuadFilter {
  double min_side_px = 6.0;
  double min_perimeter_px = 24.0;
  double max_perimeter_px = 1e9;
  double dp_epsilon_frac = 0.04;  ///< Douglas-Peucker tolerance, fraction of the contour's length
  double min_border_px = 1.0;     ///< corners must lie this far inside the image
  int image_width = 0;
  int image_height = 0;
};

/// Moves each side of a quad (corners clockwise on screen) by `distance_px` along its outward normal
/// (negative: inwards) and returns the new corners. False for a degenerate quad.
///
/// Corners of pixel-level detectors (OpenCV's ArUco without refinement) are vertices of the traced
/// contour, i.e. centres of the outermost dark pixels, half a pixel inside the edges where fidpose puts
/// its corners: `offsetQuad(corners, -0.5, out)` converts fidpose's corners to that convention.
bool offsetQuad(const Point2 in[4], double distance_px, Point2 out[4]);

/// Simplifies a closed contour with Douglas-Peucker (Douglas & Peucker 1973) and returns true when it is a
/// convex quadrilateral that passes `filter`. Corners are moved half a pixel outwards, from the centres of
/// the border pixels to the dark region's edge. Allocates nothing (fixed-depth explicit stack).
bool fitQuad(const ContourPoint* points, int count, const QuadFilter& filter, Quad* quad);

}  // namespace fidpose
