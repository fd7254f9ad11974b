// SPDX-License-Identifier: Apache-2.0
#pragma once
// A corner from two fitted sides: the intersection of two EdgeLines (edge_refine.hpp) in the image and
// its covariance from theirs. Sides fitted in the undistorted plane meet in side_frame.hpp instead.

#include "detect/edge_refine.hpp"

namespace fidpose {

/// Intersection of two fitted lines and its 2x2 covariance (xx, xy, yy), the lines' errors independent.
/// When `jac` is given it receives d(p) / d(angle, offset) of each line: jac[k][row][col] for line k,
/// row x or y, col angle or offset (to combine corners that share a line into a joint covariance).
bool intersectEdges(const EdgeLine& l0, const EdgeLine& l1, Point2* p, double cov[3],
                    double jac[2][2][2] = nullptr);

}  // namespace fidpose
