// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "detect/detection.hpp"
#include "image/image_view.hpp"

namespace fidpose {

class UndistortionMap;

/// Standard deviation given to a corner that could not be refined: the pixel-level corner of the traced
/// contour, uniform quantisation over one pixel (1/sqrt(12)) inflated for the contour's jaggedness.
inline constexpr double kCoarseCornerSigmaPx = 0.5;

/// Refines the four corners of `det` on the grey image: fits each side of the marker's outer square as a
/// blurred step edge (edge_refine.hpp) in a band that stays inside the black border (`grid` cells per side)
/// and intersects neighbouring sides. Fills corner_sigma_px and corner_cov_px2 from the fits. A side whose
/// fit fails leaves its two corners at the pixel-level estimate with kCoarseCornerSigmaPx.
///
/// With `undistortion` (the camera's table, its size the image's), each side is fitted as a straight line
/// of the undistorted normalised plane (side_frame.hpp) in a band that follows its curve in the image, the
/// sides are intersected there, and the corners and their covariances are mapped back to pixels through the
/// camera's projection and its Jacobian. Without it, the sides are straight lines of the image.
///
/// A coded marker's sides whose cells are too shallow for the band to keep clear of the border's inner edge
/// are fitted with that edge in the model (the printed cells beyond it from the dictionary), rising by
/// `white_level` times the outer edge's contrast where a cell is white (the white cells' level over the
/// surround's, above the border's: 1 on white paper, more for a marker printed straight onto grey).
///
/// With `tone` (256 linear intensities, one per grey level: the camera's tone curve undone), the sides
/// are fitted in linear intensity, where a blurred edge is the symmetric step the model assumes.
void refineCorners(const ImageView& image, int grid, MarkerDetection* det,
                   const UndistortionMap* undistortion = nullptr, double white_level = 1.0,
                   const float* tone = nullptr);

/// Sets corner `c` of `det` to the pixel-level uncertainty.
void setCoarseCornerSigma(MarkerDetection* det, int c);

}  // namespace fidpose
