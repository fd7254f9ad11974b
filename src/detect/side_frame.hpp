// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "core/geometry2d.hpp"
#include "detect/edge_refine.hpp"
#include "detect/undistortion_map.hpp"

namespace fidpose {

/// Where one side of a marker is fitted when the camera's distortion is known: the affine image of the
/// undistorted normalised plane that agrees with the image to first order at the side's middle,
///
///     r(x) = p_m + A (x - x_m),   A = d(pixel) / d(x) at x_m,  x_m the undistorted point of pixel p_m.
///
/// A straight 3D edge is straight in x and so in r; near p_m, r is the pixel position, so distances in r
/// are pixels there (the edge model's spread keeps its meaning), and far from it only the scale drifts.
struct SideFrame {
  Point2 p_m;               ///< the side's middle, pixels
  Point2 x_m;               ///< its undistorted normalised coordinates
  double A[2][2] = {};      ///< d(pixel) / d(x) at x_m
  double A_inv[2][2] = {};  ///< its inverse

  /// r of normalised coordinates `x`.
  [[nodiscard]] Point2 fromNormalized(Point2 x) const {
    const Point2 d = x - x_m;
    return {p_m.x + A[0][0] * d.x + A[0][1] * d.y, p_m.y + A[1][0] * d.x + A[1][1] * d.y};
  }
  /// Normalised coordinates of frame point `r`.
  [[nodiscard]] Point2 toNormalized(Point2 r) const {
    const Point2 d = r - p_m;
    return {x_m.x + A_inv[0][0] * d.x + A_inv[0][1] * d.y, x_m.y + A_inv[1][0] * d.x + A_inv[1][1] * d.y};
  }
};

/// The frame of the side whose middle is at pixel `p_m`. False when the point cannot be undistorted or
/// the distortion's Jacobian there is singular.
bool makeSideFrame(const UndistortionMap& map, Point2 p_m, SideFrame* frame);

/// Intersection of two lines fitted in their side frames (each EdgeLine in the coordinates r of its own
/// frame), taken in the normalised plane and mapped to pixels through the camera. `p` is in pixels, `cov`
/// its 2x2 covariance (xx, xy, yy) with the lines' errors independent, and `jac[k][row][col]` d(p) /
/// d(angle, offset) of line k, as intersectEdges() (edge_intersection.hpp) gives them. False for (nearly)
/// parallel lines or a corner that does not project.
bool intersectInFrames(const UndistortionMap& map, const EdgeLine& l0, const SideFrame& f0,
                       const EdgeLine& l1, const SideFrame& f1, Point2* p, double cov[3],
                       double jac[2][2][2]);

}  // namespace fidpose
