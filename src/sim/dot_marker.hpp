// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "dots/dot_layout.hpp"

namespace fidpose {

// The dot markers' geometry is the dots module's (dots/dot_layout.hpp): the renderer draws exactly what
// the detector reads. In units of the side L: a black frame kDotFrameWidth wide, k = 1..kMaxDots dots of
// radius kDotRadius on a 3 x 3 grid of pitch kDotPitch laid out as die faces, a white quiet zone.
using fidpose::dotLayout;
using fidpose::kDotFrameWidth;
using fidpose::kDotPitch;
using fidpose::kDotRadius;
using fidpose::kMaxDots;

inline constexpr double kDotCell = 0.125;  ///< quiet-zone cell / L (as a coded 6x6 marker's cell)

}  // namespace fidpose
