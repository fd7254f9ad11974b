// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "core/geometry2d.hpp"

namespace fidpose {

/// Geometry of the dot markers (the spacecraft paper's markers), in units of the marker side L, marker
/// frame M (origin at the centre, x right, y up as printed):
///   - a black square frame of outer side L and width kDotFrameWidth * L;
///   - k = 1..kMaxDots circular dots of radius kDotRadius * L on a 3 x 3 grid of pitch kDotPitch * L
///     centred on the marker, laid out like the faces of a die (dotLayout);
///   - dots black on the white interior, or (inverse polarity) white dots on an all-black square.
/// The layout is invariant under a half turn for every k (and a quarter turn for k = 1, 4, 5, 8, 9), so
/// the image does not tell a dot marker's vertex order: the pose stage resolves it through the map.
inline constexpr int kMaxDots = 9;
inline constexpr double kDotFrameWidth = 0.125;  ///< frame width / L
inline constexpr double kDotPitch = 0.22;        ///< grid pitch / L
inline constexpr double kDotRadius = 0.06;       ///< dot radius / L

/// Grid occupancy of the die face with k dots as a 9-bit mask, bit (row * 3 + col) with row 0 at the
/// top and col 0 at the left as printed; 0 when k is outside 1..kMaxDots.
/// Faces: 1 centre; 2 top-left + bottom-right; 3 = 2 + centre; 4 corners; 5 = 4 + centre;
/// 6 left and right columns; 7 = 6 + centre; 8 all but the centre; 9 all.
unsigned dotLayoutMask(int k);

/// Writes the k dot centres (marker frame, units of L, y up) into `centres` (room for kMaxDots) and
/// returns k, or 0 when k is outside 1..kMaxDots.
int dotLayout(int k, Point2* centres);

/// A 3 x 3 occupancy mask turned a quarter turn (90 degrees on the page, either way consistently).
unsigned rotateDotMask(unsigned mask);

}  // namespace fidpose
